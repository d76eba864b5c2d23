#pragma once
// The colours of values beyond a frame's colour range, per colour map: far from every colour of
// the map, so that a particle beyond the range is seen as such. The frames draw them, and run.json
// names them for whoever draws the series again. No VTK here.

#include <array>

#include "sph/data/scene.hpp"

namespace sph {

/// RGB in [0, 1].
constexpr std::array<double, 3> above_range_colour(ColorMap map) {
    switch (map) {
        case ColorMap::inferno:
            return {0.25, 0.75, 0.95};  // sky blue: inferno has no blue
        case ColorMap::coolwarm:
            return {0.95, 0.85, 0.10};  // yellow beyond the red end
        case ColorMap::viridis:
        case ColorMap::grey:
            break;
    }
    return {0.86, 0.08, 0.24};  // crimson: viridis and grey have no red
}

constexpr std::array<double, 3> below_range_colour(ColorMap map) {
    switch (map) {
        case ColorMap::coolwarm:
            return {0.10, 0.75, 0.30};  // green beyond the blue end
        case ColorMap::grey:
            return {0.20, 0.40, 0.90};
        case ColorMap::viridis:
        case ColorMap::inferno:
            break;
    }
    return {0.50, 0.50, 0.50};  // mid grey: 62 of 255 or more from every entry of either map
}

}  // namespace sph
