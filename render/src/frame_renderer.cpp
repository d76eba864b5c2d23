#include "sph/render/frame_renderer.hpp"

#include "sph/data/names.hpp"
#include "sph/io/files.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/vtk_files.hpp"
#include "sph/render/vtp_series.hpp"
#include "colour_bar.hpp"
#include "fonts.hpp"
#include "pixel_rows.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace sph::render {
namespace {

// A flat disc of radius 1 (in units of the splat's scale): everything outside is discarded.
constexpr const char* disc_shader =
    "//VTK::Color::Impl\n"
    "if (dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy) > 1.0) { discard; }\n";

// The box the frame shows: the scene's, or the one round the walls' particles, a particle's
// diameter h beyond their centres.
Domain framed_box(const FrameStyle& style) {
    Domain box = style.box;
    for (const auto& [x, y] : style.wall_particles) {
        box.x0 = std::min(box.x0, x - style.h);
        box.x1 = std::max(box.x1, x + style.h);
        box.y0 = std::min(box.y0, y - style.h);
        box.y1 = std::max(box.y1, y + style.h);
    }
    return box;
}

}  // namespace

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
    vtkNew<vtkPolyData> wall_cloud;  // walls of dummy particles: fixed, set once
    vtkNew<vtkPointGaussianMapper> wall_discs;
    vtkNew<vtkPolyDataMapper> wall_dots;
    vtkNew<vtkActor> wall_particles;
    vtkNew<vtkPolyData> wall_band;
    vtkNew<vtkPolyDataMapper> wall_mapper;
    vtkNew<vtkActor> walls;
    vtkNew<vtkTextActor> title, clock, bar_title;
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
    p.table = make_lookup_table(style.map, style.range);

    p.cloud->SetPoints(p.points);
    p.cloud->SetVerts(p.vertices);
    p.values->SetName(std::string(to_string(style.field)).c_str());
    p.cloud->GetPointData()->SetScalars(p.values);

    // Camera: parallel projection, the box where the layout puts it; with walls of dummy
    // particles, the box round their layers, whose outer discs' edge the walls' band then meets.
    const Domain box = framed_box(style);
    layout_ = lay_out_frame(style.width, style.height, box);
    const FrameLayout& layout = layout_;
    const double world_per_pixel = 1.0 / layout.pixels_per_metre;
    vtkCamera* camera = p.renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetParallelScale(0.5 * style.height * world_per_pixel);
    const double centre_x = box.x0 + (0.5 * style.width - layout.box.left) * world_per_pixel;
    const double centre_y = box.y0 + (0.5 * style.height - layout.box.bottom) * world_per_pixel;
    camera->SetFocalPoint(centre_x, centre_y, 0.0);
    camera->SetPosition(centre_x, centre_y, 10.0);
    camera->SetViewUp(0.0, 1.0, 0.0);
    camera->SetClippingRange(1.0, 20.0);

    // Radius h / 2, so that particles at rest spacing h touch; never below one pixel. Discs at
    // that floor are drawn as points two pixels wide: the same to the eye, and half the frame's
    // time at 102,400 particles (25 against 52 ms rendered and read back, sph-bench-output):
    // llvmpipe rasterises a point for less than a splat's triangle.
    const double radius = std::max(0.5 * style.h, world_per_pixel);
    const bool as_dots = 0.5 * style.h < world_per_pixel;
    const auto draw_as_discs = [&](vtkPointGaussianMapper* discs, vtkPolyDataMapper* dots, vtkActor* actor) {
        if (as_dots) {
            actor->GetProperty()->SetPointSize(2.0f);
            actor->GetProperty()->LightingOff();
            return static_cast<vtkPolyDataMapper*>(dots);
        }
        discs->SetSplatShaderCode(disc_shader);
        discs->SetTriangleScale(1.0f);
        discs->EmissiveOff();
        discs->SetScaleFactor(radius);
        return static_cast<vtkPolyDataMapper*>(discs);
    };
    vtkPolyDataMapper* particle_mapper = draw_as_discs(p.discs, p.dots, p.particles);
    particle_mapper->SetInputData(p.cloud);
    particle_mapper->SetLookupTable(p.table);
    particle_mapper->SetScalarRange(p.table->GetRange());
    particle_mapper->SetScalarModeToUsePointData();
    particle_mapper->SetColorModeToMapScalars();
    p.particles->SetMapper(particle_mapper);
    p.particles->GetProperty()->SetAmbient(1.0);
    p.particles->GetProperty()->SetDiffuse(0.0);
    p.particles->GetProperty()->SetSpecular(0.0);

    make_wall_band(box, style.h, layout.wall_pixels * world_per_pixel, -0.01, p.wall_band);  // behind the discs
    p.wall_mapper->SetInputData(p.wall_band);
    p.walls->SetMapper(p.wall_mapper);
    p.walls->GetProperty()->SetColor(wall_colour[0], wall_colour[1], wall_colour[2]);
    p.walls->GetProperty()->LightingOff();

    p.renderer->SetBackground(background[0], background[1], background[2]);
    // FXAA, a pass over the finished image, costs less than multisampling on llvmpipe, which
    // shades every pixel four times; both cost more than the frame without (README).
    p.renderer->SetUseFXAA(style.antialias);

    p.renderer->AddActor(p.walls);
    if (!style.wall_particles.empty()) {
        vtkNew<vtkPoints> points;
        vtkNew<vtkCellArray> vertices;
        for (const auto& [x, y] : style.wall_particles) {
            const vtkIdType id = points->InsertNextPoint(x, y, 0.0);
            vertices->InsertNextCell(1, &id);
        }
        p.wall_cloud->SetPoints(points);
        p.wall_cloud->SetVerts(vertices);
        vtkPolyDataMapper* mapper = draw_as_discs(p.wall_discs, p.wall_dots, p.wall_particles);
        mapper->SetInputData(p.wall_cloud);
        mapper->ScalarVisibilityOff();
        p.wall_particles->SetMapper(mapper);
        p.wall_particles->GetProperty()->SetColor(wall_particle_colour[0], wall_particle_colour[1],
                                                  wall_particle_colour[2]);
        p.wall_particles->GetProperty()->SetAmbient(1.0);
        p.wall_particles->GetProperty()->SetDiffuse(0.0);
        p.wall_particles->GetProperty()->SetSpecular(0.0);
        p.renderer->AddActor(p.wall_particles);
    }
    p.renderer->AddActor(p.particles);
    if (layout.decorated) add_decorations(layout);

    p.window->SetOffScreenRendering(1);
    p.window->SetMultiSamples(0);
    // Frames are read back, never shown: presenting each one to the X server cost more than
    // drawing it (59M instructions of a frame's 110M, 1024 x 1024, callgrind).
    p.window->SwapBuffersOff();
    p.window->SetSize(style.width, style.height);
    p.window->AddRenderer(p.renderer);
}

void FrameRenderer::add_decorations(const FrameLayout& layout) {
    Pipeline& p = *pipeline_;
    const int u = layout.text_size;
    const auto style_text = [](vtkTextProperty* text, int size) {
        use_text_font(text);
        text->SetColor(0.1, 0.1, 0.1);
        text->SetFontSize(size);
        text->BoldOff();
        text->ItalicOff();
        text->ShadowOff();
    };

    add_colour_bar(p.renderer, {layout, p.table, style_.range, has_below_swatch(), style_text});

    // The title over the simulated time, each its own text: VTK renders a text again whenever it
    // changes, and the title's glyphs were half of a frame's text (5.6M instructions a frame of
    // the block drop with both on one line).
    for (vtkTextActor* text : {p.title.Get(), p.clock.Get(), p.bar_title.Get()}) style_text(text->GetTextProperty(), u);
    p.title->SetInput(style_.title.c_str());
    p.title->SetPosition(layout.caption_left, layout.title_bottom);
    p.clock->SetPosition(layout.caption_left, layout.clock_bottom);
    p.bar_title->SetInput(
        (std::string(to_string(style_.field)) + " [" + std::string(unit_of(style_.field)) + "]").c_str());
    p.bar_title->GetTextProperty()->SetJustificationToRight();
    p.bar_title->SetPosition(layout.bar_title_right, layout.clock_bottom);

    p.renderer->AddViewProp(p.title);
    p.renderer->AddViewProp(p.clock);
    p.renderer->AddViewProp(p.bar_title);
}

FrameRenderer::~FrameRenderer() = default;

FrameValues FrameRenderer::render(const Particles& particles, double time) {
    throw_if_display_lost();
    Pipeline& p = *pipeline_;
    const auto n = static_cast<vtkIdType>(particles.size());
    p.points->SetNumberOfPoints(n);
    p.values->SetNumberOfTuples(n);
    // Through the arrays' pointers: a virtual call per value was a tenth of the frame at 102,400
    // particles. The points are VTK's default floats, as SetPoint would have made them.
    auto* xyz = static_cast<float*>(p.points->GetVoidPointer(0));
    double* value = p.values->GetPointer(0);
    FrameValues seen;
    seen.lowest = std::numeric_limits<double>::infinity();
    seen.highest = -seen.lowest;
    const auto [lo, hi] = style_.range;
    for (vtkIdType i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        xyz[3 * k] = static_cast<float>(particles.x[k]);
        xyz[3 * k + 1] = static_cast<float>(particles.y[k]);
        xyz[3 * k + 2] = 0.0f;
        const double v = field_value(particles, k, style_.field);
        value[k] = v;
        seen.below += v < lo;
        seen.above += v > hi;
        if (std::isfinite(v)) seen.lowest = std::min(seen.lowest, v), seen.highest = std::max(seen.highest, v);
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
    return seen;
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
    // The pixel that holds the point: pixel k spans display coordinates [k, k + 1). Display
    // coordinates count rows from the bottom; images from the top.
    return {static_cast<int>(std::floor(display[0])), style_.height - 1 - static_cast<int>(std::floor(display[1]))};
}

// Speeds cannot fall below a range from 0: no swatch for them.
bool FrameRenderer::has_below_swatch() const {
    return style_.range[0] != 0.0 || style_.field != ColorField::speed;
}

PixelBox FrameRenderer::colour_strip() const {
    return render::colour_strip(layout_, has_below_swatch());
}

vtkLookupTable* FrameRenderer::lookup_table() const {
    return pipeline_->table;
}

}  // namespace sph::render
