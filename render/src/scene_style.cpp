#include "scene_style.hpp"

#include <algorithm>
#include <cmath>

#include "sph/io/text.hpp"
#include "sph/model/boundary_particles.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/model/integrator.hpp"
#include "sph/render/nice_scale.hpp"

namespace sph::visuals {

// The colour range of the run when the scene gives none, from its scales: the speed of a free
// fall from the highest particle, a quarter more for the splashes that outrun it (in frames every
// 100 steps the fastest particle was 1.21 to 1.45 times the fall's speed in the dam break, block
// drop, droplet and wave tank), and the compression the fall causes at the model's sound speed:
// in the coursework model the Mach number at sqrt(k), in the consistent one Tait's (v / c0)^2,
// with pressures from 0, where its equation holds them.
std::array<double, 2> default_range(const Scene& scene, const Particles& initial) {
    const ModelParams& p = scene.params;
    const double g = scene.terms.has(Term::gravity) ? p.g : 0.0;
    double fall = 0.0, fastest = 0.0;
    for (std::size_t i = 0; i < initial.size(); ++i) {
        fall = std::max(fall, fall_height(scene.box, p.h, g, initial.y[i]));
        fastest = std::max(fastest, std::hypot(initial.vx[i], initial.vy[i]));
    }
    const double speed = 1.25 * std::sqrt(2 * std::abs(g) * fall) + fastest;
    const bool consistent = scene.model == Model::consistent;
    const double c0 = consistent ? resolved_sound_speed(scene) : 0.0;
    const double compression = consistent ? std::clamp(speed * speed / (c0 * c0), 0.005, 0.5)
                               : p.k > 0  ? std::clamp(speed / std::sqrt(p.k), 0.01, 0.5)
                                          : 0.05;
    std::array<double, 2> range = {0.0, speed > 0 ? speed : 1.0};
    if (scene.visuals.color_by == ColorField::density) {
        range = {p.rho0 * (1 - compression), p.rho0 * (1 + 2 * compression)};
    } else if (scene.visuals.color_by == ColorField::pressure) {
        range = consistent ? std::array<double, 2>{scene.consistent.background_pressure,
                                                   scene.consistent.background_pressure + 2 * c0 * c0 * p.rho0 * compression}
                           : std::array<double, 2>{-p.k * p.rho0 * compression, 2 * p.k * p.rho0 * compression};
    }
    // A diverging map's neutral middle is zero when the range spans it.
    if (scene.visuals.colormap == ColorMap::coolwarm && range[0] < 0 && range[1] > 0) {
        const double reach = std::max(-range[0], range[1]);
        range = {-reach, reach};
    }
    // Widened to round ends, which the colour bar's ticks then include.
    const render::NiceScale round = render::nice_scale(range[0], range[1], 5, true);
    return {round.lo, round.hi};
}

render::FrameStyle frame_style(const Scene& scene, const std::array<double, 2>& range) {
    render::FrameStyle style{scene.visuals.color_by, range,          scene.visuals.width,    scene.visuals.height,
                             scene.params.h,         valid_utf8(scene.name), scene.box, scene.visuals.colormap,
                             scene.visuals.antialias, {}};
    if (scene.walls == WallMode::dummy_particles) {
        const BoundaryParticles walls = boundary_particles_of(scene);
        for (std::size_t k = 0; k < walls.size(); ++k) style.wall_particles.push_back({walls.x()[k], walls.y()[k]});
    }
    return style;
}

}  // namespace sph::visuals
