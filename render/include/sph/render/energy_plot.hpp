#pragma once
// energy.png: kinetic, potential and total energy against time (and optionally the stored elastic
// energy, on an axis of its own), drawn by chart.hpp.

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace sph::render {

struct EnergySample {
    double time, kinetic, potential, total;  ///< [s], [J per m of depth]
    double elastic = std::numeric_limits<double>::quiet_NaN();  ///< when asked for (NaN: not)
};

/// The colours of the curves, RGB 0-255: kinetic, potential, total, elastic.
constexpr unsigned char energy_curve_colours[4][3] = {{214, 39, 40}, {31, 119, 180}, {20, 20, 20}, {44, 160, 44}};

/// The plot's height for a width: a wide 16:9, as time runs along it (even, for video encoders).
constexpr int energy_plot_height(int width) {
    const int height = (width * 9 + 8) / 16;
    return height + height % 2;
}

/// Draws `samples` with `title` above the chart into a width x height PNG.
void draw_energy_plot(const std::vector<EnergySample>& samples, const std::string& title, int width, int height,
                      const std::filesystem::path& file);

}  // namespace sph::render
