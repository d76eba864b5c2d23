#pragma once
// How a scene's frames look: the renderer's style for the scene (walls of dummy particles
// included) and the colour range of a run that gives none.

#include <array>

#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/render/frame_renderer.hpp"

namespace sph::visuals {

/// The colour range from the scene's scales and its initial state `initial`, widened to round ends.
std::array<double, 2> default_range(const Scene& scene, const Particles& initial);

/// The frames' style of `scene` with the colour range `range`.
render::FrameStyle frame_style(const Scene& scene, const std::array<double, 2>& range);

}  // namespace sph::visuals
