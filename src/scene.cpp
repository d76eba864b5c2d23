#include "sph/scene.hpp"

#include <cmath>

namespace sph {

long step_count(const ModelParams& params) {
    return std::lround(params.T / params.dt);
}

const char* to_string(WallMode mode) {
    switch (mode) {
        case WallMode::clamp:
            return "clamp";
        case WallMode::approach:
            return "approach";
        case WallMode::none:
            return "none";
    }
    return "?";
}

}  // namespace sph
