#pragma once

#include <functional>
#include <string>

#include "sph/data/scene.hpp"

namespace sph {

/// Where a key's value came from, for messages: "file:line" or "command line: --key"; for "" the
/// scene's source as a whole.
using KeyOrigin = std::function<std::string(const std::string& key)>;

/// Refuses the values a run cannot start with (h <= 0, dt <= 0, T < 0, e outside [0, 1], NaN,
/// particles outside the box, a scene with none inside the walls or too many, ...): throws
/// ConfigError naming where the value came from and what was expected.
void validate_scene(const Scene& scene, const KeyOrigin& origin);

}  // namespace sph
