#include "sph/render/frame_renderer.hpp"

#include "sph/data/names.hpp"
#include "sph/io/files.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/vtk_files.hpp"
#include "pixel_rows.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sph::render {
namespace {

// Viridis at five points (van der Walt and Smith, matplotlib's default colour map): perceptually
// uniform and readable in grey, so that a speed field looks like what it is.
constexpr double viridis[5][3] = {
    {0.267, 0.005, 0.329}, {0.229, 0.322, 0.546}, {0.128, 0.567, 0.551}, {0.369, 0.789, 0.383}, {0.993, 0.906, 0.144},
};

// A flat disc of radius 1 (in units of the splat's scale): everything outside is discarded.
constexpr const char* disc_shader =
    "//VTK::Color::Impl\n"
    "if (dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy) > 1.0) { discard; }\n";

// A margin of this fraction of the box's larger side keeps the walls off the frame's edge.
constexpr double margin_fraction = 0.03;
// Fractions of the frame: the box on the left, the colour bar on the right, text on top.
constexpr double box_width_fraction = 0.80, box_height_fraction = 0.90;

}  // namespace

vtkLookupTable* make_lookup_table(const std::array<double, 2>& range) {
    auto* table = vtkLookupTable::New();
    const int entries = 256;
    table->SetNumberOfTableValues(entries);
    for (int i = 0; i < entries; ++i) {
        const double at = 4.0 * i / (entries - 1);
        const int k = std::min(static_cast<int>(at), 3);
        const double f = at - k;
        double rgb[3];
        for (int c = 0; c < 3; ++c) rgb[c] = viridis[k][c] + f * (viridis[k + 1][c] - viridis[k][c]);
        table->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
    }
    table->SetRange(range[0], range[1] > range[0] ? range[1] : range[0] + 1e-12);
    table->SetNanColor(1.0, 0.0, 1.0, 1.0);
    table->UseBelowRangeColorOff();
    table->UseAboveRangeColorOff();
    return table;
}

double field_value(const Particles& particles, std::size_t i, ColorField field) {
    switch (field) {
        case ColorField::speed:
            return std::hypot(particles.vx[i], particles.vy[i]);
        case ColorField::density:
            return particles.rho[i];
        case ColorField::pressure:
            return particles.p[i];
    }
    return 0.0;
}

struct FrameRenderer::Pipeline {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> vertices;
    vtkNew<vtkDoubleArray> values;
    vtkNew<vtkPolyData> cloud;
    vtkNew<vtkPointGaussianMapper> discs;
    vtkNew<vtkPolyDataMapper> dots;  // for discs a pixel across: see the constructor
    vtkNew<vtkActor> particles;
    vtkNew<vtkOutlineSource> outline;
    vtkNew<vtkPolyDataMapper> outline_mapper;
    vtkNew<vtkActor> walls;
    vtkNew<vtkScalarBarActor> colour_bar;
    vtkNew<vtkTextActor> title, clock;
    vtkNew<vtkUnsignedCharArray> read_back;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkRenderWindow> window;
    vtkLookupTable* table = nullptr;
    ~Pipeline() {
        if (table != nullptr) table->Delete();
    }
};

FrameRenderer::FrameRenderer(const FrameStyle& style) : pipeline_(std::make_unique<Pipeline>()), style_(style) {
    Pipeline& p = *pipeline_;
    p.table = make_lookup_table(style.range);

    p.cloud->SetPoints(p.points);
    p.cloud->SetVerts(p.vertices);
    p.values->SetName(std::string(to_string(style.field)).c_str());
    p.cloud->GetPointData()->SetScalars(p.values);

    // Camera: parallel projection fitting the box and a margin around it into the box's part of
    // the frame.
    const Domain& box = style.box;
    const double margin = margin_fraction * std::max(box.width(), box.height());
    const double aspect = static_cast<double>(style.width) / style.height;
    const double extent_x = box.width() + 2 * margin, extent_y = box.height() + 2 * margin;
    const double half_height =
        std::max(extent_y / (2 * box_height_fraction), extent_x / (2 * box_width_fraction * aspect));
    const double world_per_pixel = 2 * half_height / style.height;
    vtkCamera* camera = p.renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetParallelScale(half_height);
    // The box's left edge a little inside the frame's, and its middle at 45 % of the frame's
    // height, leaving the top tenth for the title and the time.
    const double visible_width = 2 * half_height * aspect, visible_height = 2 * half_height;
    const double centre_x = box.x0 - margin - 0.02 * visible_width + 0.5 * visible_width;
    const double centre_y = 0.5 * (box.y0 + box.y1) + 0.05 * visible_height;
    camera->SetFocalPoint(centre_x, centre_y, 0.0);
    camera->SetPosition(centre_x, centre_y, 10.0);
    camera->SetViewUp(0.0, 1.0, 0.0);
    camera->SetClippingRange(1.0, 20.0);

    // Radius h / 2, so that particles at rest spacing h touch; never below one pixel. Discs at
    // that floor are drawn as points two pixels wide: the same to the eye, and half the frame's
    // time at 102,400 particles (25 against 52 ms rendered and read back, sph-bench-output):
    // llvmpipe rasterises a point for less than a splat's triangle.
    const double radius = std::max(0.5 * style.h, world_per_pixel);
    vtkPolyDataMapper* particle_mapper = p.discs;
    if (0.5 * style.h < world_per_pixel) {
        particle_mapper = p.dots;
        p.particles->GetProperty()->SetPointSize(2.0f);
        p.particles->GetProperty()->LightingOff();
    } else {
        p.discs->SetSplatShaderCode(disc_shader);
        p.discs->SetTriangleScale(1.0f);
        p.discs->EmissiveOff();
        p.discs->SetScaleFactor(radius);
    }
    particle_mapper->SetInputData(p.cloud);
    particle_mapper->SetLookupTable(p.table);
    particle_mapper->SetScalarRange(p.table->GetRange());
    particle_mapper->SetScalarModeToUsePointData();
    particle_mapper->SetColorModeToMapScalars();
    p.particles->SetMapper(particle_mapper);
    p.particles->GetProperty()->SetAmbient(1.0);
    p.particles->GetProperty()->SetDiffuse(0.0);
    p.particles->GetProperty()->SetSpecular(0.0);

    p.outline->SetBounds(box.x0, box.x1, box.y0, box.y1, 0.0, 0.0);
    p.outline_mapper->SetInputConnection(p.outline->GetOutputPort());
    p.walls->SetMapper(p.outline_mapper);
    p.walls->GetProperty()->SetColor(wall_colour[0], wall_colour[1], wall_colour[2]);
    p.walls->GetProperty()->SetLineWidth(std::max(2.0, style.height / 400.0));
    p.walls->GetProperty()->LightingOff();

    p.colour_bar->SetLookupTable(p.table);
    p.colour_bar->SetTitle(
        (std::string(to_string(style.field)) + " [" + std::string(unit_of(style.field)) + "]").c_str());
    p.colour_bar->SetNumberOfLabels(5);
    p.colour_bar->SetLabelFormat("%-#6.3g");
    p.colour_bar->SetPosition(0.84, 0.08);
    p.colour_bar->SetWidth(0.14);
    p.colour_bar->SetHeight(0.72);
    p.colour_bar->SetVerticalTitleSeparation(std::max(4, style.height / 80));
    p.colour_bar->UnconstrainedFontSizeOn();
    for (vtkTextProperty* text : {p.colour_bar->GetTitleTextProperty(), p.colour_bar->GetLabelTextProperty()}) {
        text->SetColor(0.1, 0.1, 0.1);
        text->SetFontSize(std::max(10, style.height / 48));
        text->BoldOff();
        text->ItalicOff();
        text->ShadowOff();
    }

    // The title over the simulated time, each its own text: VTK renders a text again whenever it
    // changes, and the title's glyphs were half of a frame's text (5.6M instructions a frame of
    // the block drop with both on one line).
    const int font_size = std::max(10, style.height / 36);
    const int left = std::max(4, style.width / 60), title_bottom = style.height - std::max(16, style.height / 22);
    for (vtkTextActor* text : {p.title.Get(), p.clock.Get()}) {
        text->GetTextProperty()->SetColor(0.1, 0.1, 0.1);
        text->GetTextProperty()->SetFontSize(font_size);
    }
    p.title->SetInput(style.title.c_str());
    p.title->SetPosition(left, title_bottom);
    p.clock->SetPosition(left, title_bottom - (5 * font_size + 3) / 4);

    p.renderer->SetBackground(background[0], background[1], background[2]);
    p.renderer->AddActor(p.walls);
    p.renderer->AddActor(p.particles);
    p.renderer->AddViewProp(p.colour_bar);
    p.renderer->AddViewProp(p.title);
    p.renderer->AddViewProp(p.clock);

    p.window->SetOffScreenRendering(1);
    p.window->SetMultiSamples(0);  // exact colours: the render tests read them back
    // Frames are read back, never shown: presenting each one to the X server cost more than
    // drawing it (59M instructions of a frame's 110M, 1024 x 1024, callgrind).
    p.window->SwapBuffersOff();
    p.window->SetSize(style.width, style.height);
    p.window->AddRenderer(p.renderer);
}

FrameRenderer::~FrameRenderer() = default;

void FrameRenderer::render(const Particles& particles, double time) {
    throw_if_display_lost();
    Pipeline& p = *pipeline_;
    const auto n = static_cast<vtkIdType>(particles.size());
    p.points->SetNumberOfPoints(n);
    p.values->SetNumberOfTuples(n);
    // Through the arrays' pointers: a virtual call per value was a tenth of the frame at 102,400
    // particles. The points are VTK's default floats, as SetPoint would have made them.
    auto* xyz = static_cast<float*>(p.points->GetVoidPointer(0));
    double* value = p.values->GetPointer(0);
    for (vtkIdType i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        xyz[3 * k] = static_cast<float>(particles.x[k]);
        xyz[3 * k + 1] = static_cast<float>(particles.y[k]);
        xyz[3 * k + 2] = 0.0f;
        value[k] = field_value(particles, k, style_.field);
    }
    if (p.vertices->GetNumberOfCells() != n) {
        p.vertices->Reset();
        for (vtkIdType i = 0; i < n; ++i) p.vertices->InsertNextCell(1, &i);
        p.vertices->Modified();
    }
    p.points->Modified();
    p.values->Modified();
    p.cloud->Modified();
    char clock[64];
    std::snprintf(clock, sizeof clock, "t = %.4f s", time);
    p.clock->SetInput(clock);
    p.window->Render();
    if (!watching_display_) {  // the window has its X connection once it has rendered
        survive_display_loss(p.window->GetGenericDisplayId());
        watching_display_ = true;
    }
    check_display(p.window->GetGenericDisplayId());
    throw_if_display_lost();
}

void FrameRenderer::read_pixels(RgbImage& image) {
    throw_if_display_lost();
    Pipeline& p = *pipeline_;
    // The back buffer the last render drew into, read as it is, without rendering again. Its
    // rows are turned round and their alpha dropped here, while they are in this core's cache:
    // on an encoder's core the same loop took three times as long.
    const int width = style_.width, height = style_.height;
    p.window->GetRGBACharPixelData(0, 0, width - 1, height - 1, 0, p.read_back, 0);
    throw_if_display_lost();
    image.resize(width, height);
    static const RowConversion convert = fastest_rgba_to_rgb();
    const std::uint8_t* bottom_up = p.read_back->GetPointer(0);
    for (int row = 0; row < height; ++row) {
        // GL counts rows from the bottom; images from the top.
        convert(bottom_up + static_cast<std::size_t>(height - 1 - row) * width * 4, image.row(row), width);
    }
}

std::array<int, 2> FrameRenderer::pixel_of(double x, double y) const {
    vtkRenderer* renderer = pipeline_->renderer;
    renderer->SetWorldPoint(x, y, 0.0, 1.0);
    renderer->WorldToDisplay();
    double display[3];
    renderer->GetDisplayPoint(display);
    // Display coordinates count rows from the bottom; images from the top.
    return {static_cast<int>(std::lround(display[0])), style_.height - 1 - static_cast<int>(std::lround(display[1]))};
}

vtkLookupTable* FrameRenderer::lookup_table() const {
    return pipeline_->table;
}

}  // namespace sph::render
