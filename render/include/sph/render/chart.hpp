#pragma once
// Line and point charts drawn with VTK's charts into a PNG: the energy plot of every run and the
// figures of the studies (stability map, error against run time) share this one piece.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace sph::render {

using Colour = std::array<unsigned char, 3>;  ///< RGB, 0-255

struct Series {
    std::string name;  ///< the legend entry
    std::vector<double> x, y;
    Colour colour{0, 0, 0};
    enum Style { line, points, line_and_points } style = line;
    enum Marker { circle, cross, square, diamond } marker = circle;
    float width = 2.0f;  ///< line width or marker size [pixels]
};

struct Chart {
    std::string title, x_title, y_title;
    bool log_x = false, log_y = false;
    int width = 1024, height = 768;
    std::vector<Series> series;
};

/// Draws `chart` into a PNG. Throws std::runtime_error when the file cannot be written.
void draw_chart(const Chart& chart, const std::filesystem::path& file);

}  // namespace sph::render
