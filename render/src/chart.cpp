#include "sph/render/chart.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkStdString.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "sph/render/nice_scale.hpp"
#include "fonts.hpp"
#include "sph/render/png_file.hpp"

// Charts are drawn on the CPU: the text by VTK's FreeType renderer, the strokes as coverage
// (the distance of each pixel's centre to the stroke), with no GL context, so the energy plot
// needs no X server and can be drawn on any thread.

namespace sph::render {
namespace {

constexpr Colour ink{25, 25, 25}, grid{225, 225, 225};

class Canvas {
public:
    Canvas(int width, int height)
        : image_(width, height, 255) {}
    int width() const { return image_.width(); }
    int height() const { return image_.height(); }
    const RgbImage& image() const { return image_; }

    void blend(int x, int y, const Colour& colour, double alpha) {
        if (x < 0 || y < 0 || x >= image_.width() || y >= image_.height() || !(alpha > 0)) return;
        std::uint8_t* pixel = image_.pixel(x, y);
        for (int c = 0; c < 3; ++c) {
            pixel[c] = static_cast<std::uint8_t>(std::lround(pixel[c] + std::min(alpha, 1.0) * (colour[c] - pixel[c])));
        }
    }
    void fill(int x0, int y0, int x1, int y1, const Colour& colour) {
        for (int y = std::max(y0, 0); y < std::min(y1, image_.height()); ++y) {
            for (int x = std::max(x0, 0); x < std::min(x1, image_.width()); ++x) blend(x, y, colour, 1.0);
        }
    }

private:
    RgbImage image_;
};

// The strongest coverage of one series' strokes per pixel, inside a clip rectangle: segments
// that meet at a joint then do not darken it twice.
class Coverage {
public:
    Coverage(int width, int height, std::array<int, 4> clip)
        : width_(width), clip_(clip), alpha_(static_cast<std::size_t>(width) * height, 0.0f) {}

    // A segment of `thickness` pixels between two points in pixel coordinates, round-capped.
    void stroke(double ax, double ay, double bx, double by, double thickness) {
        const double r = thickness / 2, dx = bx - ax, dy = by - ay, length2 = dx * dx + dy * dy;
        const int x0 = std::max(clip_[0], static_cast<int>(std::floor(std::min(ax, bx) - r - 1)));
        const int x1 = std::min(clip_[2], static_cast<int>(std::ceil(std::max(ax, bx) + r + 1)));
        const int y0 = std::max(clip_[1], static_cast<int>(std::floor(std::min(ay, by) - r - 1)));
        const int y1 = std::min(clip_[3], static_cast<int>(std::ceil(std::max(ay, by) + r + 1)));
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                const double px = x + 0.5 - ax, py = y + 0.5 - ay;
                const double t = length2 > 0 ? std::clamp((px * dx + py * dy) / length2, 0.0, 1.0) : 0.0;
                cover(x, y, r + 0.5 - std::hypot(px - t * dx, py - t * dy));
            }
        }
    }
    // A marker of `size` pixels centred on (cx, cy).
    void mark(Series::Marker marker, double cx, double cy, double size) {
        const double r = size / 2;
        if (marker == Series::cross) {
            const double arm = r * 0.85, thickness = std::max(1.5, size / 4);
            stroke(cx - arm, cy - arm, cx + arm, cy + arm, thickness);
            stroke(cx - arm, cy + arm, cx + arm, cy - arm, thickness);
            return;
        }
        for (int y = static_cast<int>(cy - r - 1); y <= static_cast<int>(cy + r + 1); ++y) {
            for (int x = static_cast<int>(cx - r - 1); x <= static_cast<int>(cx + r + 1); ++x) {
                if (x < clip_[0] || x >= clip_[2] || y < clip_[1] || y >= clip_[3]) continue;
                const double px = std::abs(x + 0.5 - cx), py = std::abs(y + 0.5 - cy);
                const double outside = marker == Series::square    ? std::max(px, py) - r * 0.9
                                       : marker == Series::diamond ? (px + py) / std::sqrt(2.0) - r * 0.8
                                                                   : std::hypot(px, py) - r;
                cover(x, y, 0.5 - outside);
            }
        }
    }
    void paint(Canvas& canvas, const Colour& colour) const {
        for (int y = clip_[1]; y < clip_[3]; ++y) {
            for (int x = clip_[0]; x < clip_[2]; ++x)
                canvas.blend(x, y, colour, alpha_[static_cast<std::size_t>(y) * width_ + x]);
        }
    }

private:
    void cover(int x, int y, double alpha) {
        if (!(alpha > 0)) return;
        float& a = alpha_[static_cast<std::size_t>(y) * width_ + x];
        a = std::max(a, static_cast<float>(std::min(alpha, 1.0)));
    }
    int width_;
    std::array<int, 4> clip_;  // x0, y0, x1, y1 (exclusive)
    std::vector<float> alpha_;
};

// A line of text rendered by VTK's FreeType renderer: RGBA, rows from the bottom.
struct Text {
    vtkSmartPointer<vtkImageData> image = vtkSmartPointer<vtkImageData>::New();
    int width = 0, height = 0;
};

Text render_text(const std::string& text, int size, bool bold = false, bool vertical = false) {
    Text rendered;
    if (text.empty()) return rendered;
    vtkNew<vtkTextProperty> style;
    use_text_font(style);
    style->SetFontSize(size);
    style->SetBold(bold);
    style->SetColor(ink[0] / 255.0, ink[1] / 255.0, ink[2] / 255.0);
    style->SetOrientation(vertical ? 90.0 : 0.0);
    int dims[2] = {0, 0};
    // 72 dpi: a font size in points is then a size in pixels, as in the frames' captions.
    if (!vtkTextRenderer::GetInstance()->RenderString(style, vtkStdString(text), rendered.image, dims, 72)) {
        throw std::runtime_error("chart: the text '" + text + "' could not be rendered");
    }
    rendered.width = dims[0];
    rendered.height = dims[1];
    return rendered;
}

// Draws `text` with its top-left corner at (x, y) (rows from the top).
void draw_text(Canvas& canvas, const Text& text, int x, int y) {
    vtkImageData* image = text.image;
    if (text.width == 0) return;
    int extent[6];
    image->GetExtent(extent);
    const int components = image->GetNumberOfScalarComponents();
    for (int row = 0; row < text.height; ++row) {
        for (int column = 0; column < text.width; ++column) {
            const auto* pixel = static_cast<const unsigned char*>(
                image->GetScalarPointer(extent[0] + column, extent[2] + text.height - 1 - row, 0));
            const double alpha = components == 4 ? pixel[3] / 255.0 : 1.0;
            canvas.blend(x + column, y + row, {pixel[0], pixel[1], pixel[2]}, alpha);
        }
    }
}

struct Axis {
    double lo = 0, hi = 1;
    bool log = false;
    std::vector<double> ticks;
    std::vector<std::string> labels;
};

// Ticks at 1, 2 or 5 times a power of ten (decades on a log axis), the range widened to them.
Axis make_axis(double lo, double hi, bool log) {
    Axis axis;
    axis.log = log;
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (log) {
        int first = static_cast<int>(std::floor(std::log10(lo / 1.3))),
            last = static_cast<int>(std::ceil(std::log10(hi * 1.3)));
        if (last == first) ++last;
        axis.lo = std::pow(10.0, first);
        axis.hi = std::pow(10.0, last);
        const int every = std::max(1, (last - first + 7) / 8);
        for (int e = first; e <= last; e += every) {
            axis.ticks.push_back(std::pow(10.0, e));
            axis.labels.push_back(tick_label(axis.ticks.back(), std::max(0, -e)));
        }
        return axis;
    }
    const NiceScale scale = nice_scale(lo, hi, 6, true);
    axis.lo = scale.lo;
    axis.hi = scale.hi;
    axis.ticks = scale.ticks;
    axis.labels = scale.labels;
    return axis;
}

double fraction_of(const Axis& axis, double value) {
    if (axis.log) return (std::log10(value) - std::log10(axis.lo)) / (std::log10(axis.hi) - std::log10(axis.lo));
    return (value - axis.lo) / (axis.hi - axis.lo);
}

// The pixels of a line: consecutive points in one pixel column collapse to the first, the lowest,
// the highest and the last of them, so that 20,000 samples on 1,000 columns draw the curve's
// envelope without stroking every sub-pixel step (which made a flat curve look dashed).
std::vector<std::array<double, 2>> line_pixels(const std::vector<std::array<double, 2>>& points) {
    std::vector<std::array<double, 2>> kept;
    for (std::size_t begin = 0; begin < points.size();) {
        const double column = std::floor(points[begin][0]);
        std::size_t end = begin + 1, lowest = begin, highest = begin;
        for (; end < points.size() && std::floor(points[end][0]) == column; ++end) {
            if (points[end][1] < points[lowest][1]) lowest = end;
            if (points[end][1] > points[highest][1]) highest = end;
        }
        kept.push_back(points[begin]);
        const auto [first, second] = std::minmax(lowest, highest);
        for (const std::size_t k : {first, second, end - 1}) {
            if (k != begin && kept.back() != points[k]) kept.push_back(points[k]);
        }
        begin = end;
    }
    return kept;
}

}  // namespace

RgbImage draw_chart(const Chart& spec) {
    if (spec.width < 8 || spec.height < 8) throw std::runtime_error("chart: at least 8 x 8 pixels");
    Canvas canvas(spec.width, spec.height);
    // Text sized to the canvas, but by its width on a wide one, so that a 16:9 plot's legend and
    // labels read at 100 % (15 pixels at 1024 x 576).
    const double base = std::min(1.0 * spec.width, 1.5 * spec.height);
    const int label_size = std::max(10, static_cast<int>(base / 55)), title_size = std::max(12, static_cast<int>(base / 40));
    const int axis_title_size = std::max(10, static_cast<int>(base / 48)), pad = std::max(6, static_cast<int>(base / 90));

    // Ranges over the finite values (positive ones on a log axis), of the series on one side when
    // `side` is given.
    enum Side { both, left_side, right_side };
    const auto range_of = [&](std::vector<double> Series::*values, bool log, Side side) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Series& series : spec.series) {
            if (side != both && series.right_axis != (side == right_side)) continue;
            for (const double v : series.*values) {
                if (std::isfinite(v) && (!log || v > 0)) lo = std::min(lo, v), hi = std::max(hi, v);
            }
        }
        return std::array<double, 2>{lo, hi};
    };
    const bool two_axes = std::any_of(spec.series.begin(), spec.series.end(), [](const Series& s) { return s.right_axis; });
    const auto [x_lo, x_hi] = range_of(&Series::x, spec.log_x, both);
    const auto [y_lo, y_hi] = range_of(&Series::y, spec.log_y, two_axes ? left_side : both);
    const auto [y2_lo, y2_hi] = range_of(&Series::y, spec.log_y, right_side);
    const Axis x_axis = make_axis(x_lo, x_hi, spec.log_x), y_axis = make_axis(y_lo, y_hi, spec.log_y);
    const Axis y2_axis = two_axes ? make_axis(y2_lo, y2_hi, spec.log_y) : Axis{};

    std::vector<Text> x_labels(x_axis.labels.size()), y_labels(y_axis.labels.size()), y2_labels(y2_axis.labels.size());
    int widest_y_label = 0, widest_y2_label = 0, label_height = 0;
    for (std::size_t k = 0; k < x_labels.size(); ++k) {
        x_labels[k] = render_text(x_axis.labels[k], label_size);
        label_height = std::max(label_height, x_labels[k].height);
    }
    for (std::size_t k = 0; k < y_labels.size(); ++k) {
        y_labels[k] = render_text(y_axis.labels[k], label_size);
        widest_y_label = std::max(widest_y_label, y_labels[k].width);
    }
    for (std::size_t k = 0; k < y2_labels.size(); ++k) {
        y2_labels[k] = render_text(y2_axis.labels[k], label_size);
        widest_y2_label = std::max(widest_y2_label, y2_labels[k].width);
    }
    const Text title = render_text(spec.title, title_size, true), x_title = render_text(spec.x_title, axis_title_size);
    const Text y_title = render_text(spec.y_title, axis_title_size, false, true);
    const Text y2_title = two_axes ? render_text(spec.right_y_title, axis_title_size, false, true) : Text{};
    std::vector<Text> names;
    int widest_name = 0;
    for (const Series& series : spec.series) {
        names.push_back(render_text(series.name, label_size));
        widest_name = std::max(widest_name, names.back().width);
    }
    const int sample = 3 * label_size, tick = std::max(4, pad / 2);

    // The plot area: what the titles, labels and legend leave. On a canvas too small for them
    // (energy.png takes the frames' size, which may be a thumbnail) only the curves are drawn.
    int left = pad + y_title.width + pad + widest_y_label + tick + pad / 2;
    const int right_axis_width = two_axes ? tick + pad / 2 + widest_y2_label + pad + y2_title.width + pad : 0;
    int right = spec.width - (pad + sample + pad / 2 + widest_name + 2 * pad) - right_axis_width;
    int top = pad + title.height + 2 * pad;
    int bottom = spec.height - (pad + x_title.height + pad + label_height + tick + pad / 2);
    const bool labelled = right - left >= 64 && bottom - top >= 64;
    if (!labelled) {
        left = top = 1;
        right = spec.width - 2;
        bottom = spec.height - 2;
    }
    const auto px = [&](double x) { return left + fraction_of(x_axis, x) * (right - left); };
    const auto row_on = [&](const Axis& axis, double y) { return bottom - fraction_of(axis, y) * (bottom - top); };
    const auto py = [&](double y) { return row_on(y_axis, y); };

    for (const double t : x_axis.ticks)
        canvas.fill(static_cast<int>(px(t)), top, static_cast<int>(px(t)) + 1, bottom, grid);
    for (const double t : y_axis.ticks)
        canvas.fill(left, static_cast<int>(py(t)), right, static_cast<int>(py(t)) + 1, grid);
    for (const Series& series : spec.series) {
        Coverage coverage(spec.width, spec.height, {left, top, right + 1, bottom + 1});
        std::vector<std::array<double, 2>> points;
        const auto flush_line = [&] {
            const auto pixels = line_pixels(points);
            for (std::size_t k = 1; k < pixels.size(); ++k) {
                coverage.stroke(pixels[k - 1][0], pixels[k - 1][1], pixels[k][0], pixels[k][1], series.width);
            }
            points.clear();
        };
        const Axis& series_axis = series.right_axis ? y2_axis : y_axis;
        const auto to_row = [&](double y) { return row_on(series_axis, y); };
        for (std::size_t k = 0; k < series.x.size() && k < series.y.size(); ++k) {
            const double x = series.x[k], y = series.y[k];
            const bool shown = std::isfinite(x) && std::isfinite(y) && (!spec.log_x || x > 0) && (!spec.log_y || y > 0);
            if (!shown) {
                flush_line();  // a gap in the line
                continue;
            }
            if (series.style != Series::points) points.push_back({px(x), to_row(y)});
            if (series.style != Series::line) {
                const double size = series.style == Series::points ? 2.5 * series.width : 2.0 * series.width;
                coverage.mark(series.marker, px(x), to_row(y), size);
            }
        }
        flush_line();
        coverage.paint(canvas, series.colour);
    }

    // The frame, ticks and labels.
    canvas.fill(left, top, right + 1, top + 1, ink);
    canvas.fill(left, bottom, right + 1, bottom + 1, ink);
    canvas.fill(left, top, left + 1, bottom + 1, ink);
    canvas.fill(right, top, right + 1, bottom + 1, ink);
    if (!labelled) return canvas.image();
    for (std::size_t k = 0; k < x_axis.ticks.size(); ++k) {
        const int x = static_cast<int>(px(x_axis.ticks[k]));
        canvas.fill(x, bottom, x + 1, bottom + tick, ink);
        draw_text(canvas, x_labels[k], x - x_labels[k].width / 2, bottom + tick + pad / 2);
    }
    for (std::size_t k = 0; k < y_axis.ticks.size(); ++k) {
        const int y = static_cast<int>(py(y_axis.ticks[k]));
        canvas.fill(left - tick, y, left, y + 1, ink);
        draw_text(canvas, y_labels[k], left - tick - pad / 2 - y_labels[k].width, y - y_labels[k].height / 2);
    }
    for (std::size_t k = 0; k < y2_axis.ticks.size(); ++k) {
        const int y = static_cast<int>(row_on(y2_axis, y2_axis.ticks[k]));
        canvas.fill(right + 1, y, right + 1 + tick, y + 1, ink);
        draw_text(canvas, y2_labels[k], right + 1 + tick + pad / 2, y - y2_labels[k].height / 2);
    }
    if (two_axes) draw_text(canvas, y2_title, right + 1 + tick + pad / 2 + widest_y2_label + pad, (top + bottom - y2_title.height) / 2);
    draw_text(canvas, title, (spec.width - title.width) / 2, pad);
    draw_text(canvas, x_title, (left + right - x_title.width) / 2, spec.height - pad - x_title.height);
    draw_text(canvas, y_title, pad, (top + bottom - y_title.height) / 2);

    // The legend, right of the plot, centred on it.
    const int row = label_size * 3 / 2, legend_left = right + right_axis_width + 2 * pad;
    int y = (top + bottom) / 2 - row * static_cast<int>(spec.series.size()) / 2;
    for (std::size_t k = 0; k < spec.series.size(); ++k, y += row) {
        const Series& series = spec.series[k];
        Coverage coverage(spec.width, spec.height, {legend_left, y, spec.width, y + row});
        const double middle = y + row / 2.0;
        if (series.style != Series::points)
            coverage.stroke(legend_left, middle, legend_left + sample, middle, series.width);
        if (series.style != Series::line)
            coverage.mark(series.marker, legend_left + sample / 2.0, middle, 2.5 * series.width);
        coverage.paint(canvas, series.colour);
        draw_text(canvas, names[k], legend_left + sample + pad / 2, static_cast<int>(middle) - names[k].height / 2);
    }
    return canvas.image();
}

void draw_chart(const Chart& chart, const std::filesystem::path& file) {
    write_png(encode_png(draw_chart(chart)), file);
}

}  // namespace sph::render
