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

const char* to_string(ColorField field) {
    switch (field) {
        case ColorField::speed:
            return "speed";
        case ColorField::density:
            return "density";
        case ColorField::pressure:
            return "pressure";
    }
    return "?";
}

const char* to_string(DtMode mode) {
    return mode == DtMode::fixed ? "fixed" : "adaptive";
}

const char* to_string(Scheme scheme) {
    return scheme == Scheme::coursework ? "coursework" : "second-order";
}

const char* unit_of(ColorField field) {
    switch (field) {
        case ColorField::speed:
            return "m/s";
        case ColorField::density:
            return "kg/m^3";
        case ColorField::pressure:
            return "Pa";
    }
    return "?";
}

}  // namespace sph
