#pragma once
// Listed colour maps: 256 RGB entries in [0, 1], from the lowest value to the highest.

#include <array>

namespace sph::render {

extern const std::array<std::array<double, 3>, 256> viridis_table, inferno_table;

}  // namespace sph::render
