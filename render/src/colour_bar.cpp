#include "colour_bar.hpp"

#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "sph/render/nice_scale.hpp"

namespace sph::render {
namespace {

// A swatch is a square-ish block of 0.8 text sizes, 0.4 apart from the strip.
constexpr double swatch_u = 0.8, swatch_gap_u = 0.4, tick_u = 0.3;

// Rectangles of one colour each, in pixels.
class Quads {
public:
    Quads() { colours_->SetNumberOfComponents(3); }
    void add(double x0, double y0, double x1, double y1, const unsigned char colour[3]) {
        const vtkIdType first = points_->GetNumberOfPoints();
        const double corners[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        for (int c = 0; c < 4; ++c) {
            points_->InsertNextPoint(corners[c][0], corners[c][1], 0.0);
            colours_->InsertNextTypedTuple(colour);
        }
        const vtkIdType quad[4] = {first, first + 1, first + 2, first + 3};
        cells_->InsertNextCell(4, quad);
    }
    void add_to(vtkRenderer* renderer) {
        vtkNew<vtkPolyData> data;
        data->SetPoints(points_);
        data->SetPolys(cells_);
        data->GetPointData()->SetScalars(colours_);
        vtkNew<vtkPolyDataMapper2D> mapper;
        mapper->SetInputData(data);
        mapper->SetColorModeToDirectScalars();
        vtkNew<vtkActor2D> actor;
        actor->SetMapper(mapper);
        renderer->AddViewProp(actor);
    }

private:
    vtkNew<vtkPoints> points_;
    vtkNew<vtkCellArray> cells_;
    vtkNew<vtkUnsignedCharArray> colours_;
};

void rgb_bytes(const double rgb[3], unsigned char out[3]) {
    for (int c = 0; c < 3; ++c) out[c] = static_cast<unsigned char>(std::lround(255 * std::clamp(rgb[c], 0.0, 1.0)));
}

}  // namespace

PixelBox colour_strip(const FrameLayout& layout, bool below_swatch) {
    const double reserved = std::round((swatch_u + swatch_gap_u) * layout.text_size);
    PixelBox strip = layout.bar;
    strip.height -= reserved * (below_swatch ? 2 : 1);
    if (below_swatch) strip.bottom += reserved;
    return strip;
}

void add_colour_bar(vtkRenderer* renderer, const ColourBarSpec& spec) {
    const FrameLayout& layout = spec.layout;
    const int u = layout.text_size;
    const auto [lo, hi] = spec.range;
    const PixelBox strip = colour_strip(layout, spec.below_swatch);
    const double swatch = std::round(swatch_u * u);

    Quads quads;
    // One quad per entry of the table, each in its entry's colour: the strip shows the table.
    const int entries = static_cast<int>(spec.table->GetNumberOfTableValues());
    for (int k = 0; k < entries; ++k) {
        double rgb[3];
        spec.table->GetTableValue(k, rgb);
        unsigned char colour[3];
        rgb_bytes(rgb, colour);
        const double y0 = strip.bottom + strip.height * k / entries, y1 = strip.bottom + strip.height * (k + 1) / entries;
        quads.add(strip.left, y0, strip.right(), y1, colour);
    }
    unsigned char above[3], below[3];
    rgb_bytes(spec.table->GetAboveRangeColor(), above);
    rgb_bytes(spec.table->GetBelowRangeColor(), below);
    quads.add(strip.left, layout.bar.top() - swatch, strip.right(), layout.bar.top(), above);
    if (spec.below_swatch) quads.add(strip.left, layout.bar.bottom, strip.right(), layout.bar.bottom + swatch, below);

    // Ticks and labels at round values, each at its value's height on the strip.
    const NiceScale scale = nice_scale(lo, hi, 5, false);
    const unsigned char ink[3] = {25, 25, 25};
    const double tick = std::max(2.0, std::round(tick_u * u)), line = std::max(1.0, std::round(u / 14.0));
    for (std::size_t k = 0; k < scale.ticks.size(); ++k) {
        const double y = strip.bottom + strip.height * (hi > lo ? (scale.ticks[k] - lo) / (hi - lo) : 0.5);
        quads.add(strip.right(), y - line / 2, strip.right() + tick, y + line / 2, ink);
        vtkNew<vtkTextActor> label;
        label->SetInput(scale.labels[k].c_str());
        spec.style_text(label->GetTextProperty(), u * 4 / 5);
        label->GetTextProperty()->SetVerticalJustificationToCentered();
        label->SetPosition(layout.labels_left, y);
        renderer->AddViewProp(label);
    }
    quads.add_to(renderer);
}

}  // namespace sph::render
