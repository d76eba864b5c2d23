#pragma once
// Line and point charts drawn on the CPU into a PNG (text by VTK's FreeType renderer, no GL, no
// display, any thread): the energy plot of every run and the figures of the studies (stability
// map, error against run time) share this one piece.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/render/png_file.hpp"

namespace sph::render {

using Colour = std::array<unsigned char, 3>;  ///< RGB, 0-255

struct Series {
    std::string name;  ///< the legend entry
    std::vector<double> x, y;
    Colour colour{0, 0, 0};
    enum Style { line, points, line_and_points } style = line;
    enum Marker { circle, cross, square, diamond } marker = circle;
    float width = 2.0f;  ///< line width or marker size [pixels]
    bool right_axis = false;  ///< measured on the right-hand axis (a quantity of another scale)
};

struct Chart {
    std::string title, x_title, y_title;
    std::string right_y_title;  ///< the right-hand axis, drawn when a series is measured on it
    bool log_x = false, log_y = false;
    int width = 1024, height = 768;
    std::vector<Series> series;
};

/// Draws `chart`; on a canvas too small for its titles, labels and legend, only the curves.
RgbImage draw_chart(const Chart& chart);
/// Draws `chart` into a PNG. Throws std::runtime_error when the file cannot be written.
void draw_chart(const Chart& chart, const std::filesystem::path& file);

}  // namespace sph::render
