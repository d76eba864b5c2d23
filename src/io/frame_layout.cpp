#include "sph/io/frame_layout.hpp"

#include <algorithm>
#include <cmath>

namespace sph {
namespace {

// Sizes in units of the text size u: the frame's margin, a caption line, the gap between the
// caption and the box, and the colour bar's column (gap, strip, gap, labels of up to six
// characters at the font's 0.55 u average advance).
constexpr double margin_u = 0.6, line_u = 1.3, caption_gap_u = 0.4;
constexpr double bar_gap_u = 1.0, bar_u = 1.0, label_gap_u = 0.6, labels_u = 3.2;
// The clock and the colour bar's title share the caption's lower line: "t = 10.0000 s", a gap and
// "density [kg/m³]", 30 characters at 0.55 u.
constexpr double clock_line_u = 17.0;

int text_size_for(int width, int height) {
    return std::max(9, static_cast<int>(std::lround(std::min(width / 40.0, height / 16.0))));
}

struct Bands {
    double margin, caption, column;
};

Bands bands_for(int u) {
    return {std::round(margin_u * u), 2 * std::round(line_u * u) + std::round(caption_gap_u * u),
            std::round((bar_gap_u + bar_u + label_gap_u + labels_u) * u)};
}

}  // namespace

FrameLayout lay_out_frame(int width, int height, const Domain& box) {
    FrameLayout layout;
    const int u = text_size_for(width, height);
    layout.text_size = u;
    layout.wall_pixels = std::max(2.0, std::round(u / 8.0));
    const Bands bands = bands_for(u);
    double free_width = width - 2 * bands.margin - bands.column;
    double free_height = height - 2 * bands.margin - bands.caption;
    // Text that would take more than half the frame is left out: a thumbnail shows the box only.
    layout.decorated = free_width >= 0.5 * width && free_height >= 0.5 * height;
    const double margin = layout.decorated ? bands.margin : std::max(1.0, layout.wall_pixels);
    if (!layout.decorated) {
        free_width = width - 2 * margin;
        free_height = height - 2 * margin;
    }
    const double scale = std::min(free_width / box.width(), free_height / box.height());
    layout.pixels_per_metre = scale;
    layout.box.width = scale * box.width();
    layout.box.height = scale * box.height();
    layout.box.left = margin + 0.5 * (free_width - layout.box.width);
    layout.box.bottom = margin + 0.5 * (free_height - layout.box.height);
    layout.bar = {layout.box.right() + std::round(bar_gap_u * u), layout.box.bottom, std::round(bar_u * u),
                  layout.box.height};
    layout.labels_left = layout.bar.right() + std::round(label_gap_u * u);
    layout.bar_title_right = layout.box.right() + bands.column;
    layout.caption_left = layout.box.left;
    layout.clock_bottom = layout.box.top() + std::round(caption_gap_u * u);
    layout.title_bottom = layout.clock_bottom + std::round(line_u * u);
    // Over a box narrower than the clock's line needs (a tall column) the line is widened about
    // the group's centre, within the margins, so that the clock and the bar's title do not overlap.
    const double needed = std::round(clock_line_u * u);
    if (layout.decorated && layout.bar_title_right - layout.caption_left < needed) {
        const double centre = 0.5 * (layout.caption_left + layout.bar_title_right);
        const double right = std::min(width - bands.margin, std::max(centre + 0.5 * needed, bands.margin + needed));
        layout.bar_title_right = right;
        layout.caption_left = std::max(bands.margin, right - needed);
    }
    return layout;
}

int fitted_frame_height(int width, const Domain& box) {
    // The text size follows the height when the frame is wide and low, and the height the text:
    // a few rounds settle both (a smaller text leaves a taller box, so they converge).
    // Heights are worked out in double and bounded before they become ints: a tall box at a large
    // width would overflow one.
    const auto bounded = [](double height) { return static_cast<int>(std::clamp(std::ceil(height), 16.0, 8192.0)); };
    int height = width;
    for (int round = 0; round < 8; ++round) {
        const Bands bands = bands_for(text_size_for(width, height));
        const double box_height = (width - 2 * bands.margin - bands.column) * box.height() / box.width();
        const int next = bounded(2 * bands.margin + bands.caption + box_height);
        if (next == height) break;
        height = next;
    }
    // A very wide box leaves too low a frame for the caption and the bar: the least height that
    // has room for them (the box then centred in it), up to twice the width.
    while (!lay_out_frame(width, height, box).decorated && height < std::min(8192, 2 * width)) height += 2;
    if (const FrameLayout layout = lay_out_frame(width, height, box); !layout.decorated) {
        // A thumbnail: the box and its walls only.
        const double margin = std::max(1.0, layout.wall_pixels);
        height = bounded(2 * margin + (width - 2 * margin) * box.height() / box.width());
    }
    height += height % 2;
    return std::clamp(height, 16, 8192);
}

}  // namespace sph
