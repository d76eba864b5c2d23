#include "sph/data/scene.hpp"

#include <cmath>

namespace sph {

long step_count(const ModelParams& params) {
    return std::lround(params.T / params.dt);
}

}  // namespace sph
