// Headless render checks: the frame against a baseline image and against its own colour map, the
// energy plot's curves, the .vtp series read back through VTK.
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkImageDifference.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkRenderingOpenGLConfigure.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include "sph/render/chart.hpp"
#include "sph/render/energy_plot.hpp"
#include "sph/render/frame_renderer.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/png_file.hpp"
#include "sph/render/vtp_series.hpp"

#ifndef VTK_OPENGL_HAS_OSMESA
#include <sys/wait.h>
#include <unistd.h>
#include <X11/Xlib.h>
#endif

namespace sph::render {
namespace {

namespace fs = std::filesystem;

// How this process renders (HeadlessDisplay::mode), set by main.
std::string rendering_mode;

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("sph-render-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / name;
}

// A PNG as RGB rows from the top.
struct Image {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
    std::array<int, 3> at(int column, int row) const {
        const auto* p = &rgb[3 * (static_cast<std::size_t>(row) * width + column)];
        return {p[0], p[1], p[2]};
    }
};

Image read_png(const fs::path& file) {
    vtkNew<vtkPNGReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkImageData* data = reader->GetOutput();
    int dims[3];
    data->GetDimensions(dims);
    Image image{dims[0], dims[1], {}};
    const int components = data->GetNumberOfScalarComponents();
    image.rgb.resize(3 * static_cast<std::size_t>(dims[0]) * dims[1]);
    for (int row = 0; row < dims[1]; ++row) {
        for (int column = 0; column < dims[0]; ++column) {
            // VTK images count rows from the bottom.
            const auto* p = static_cast<unsigned char*>(data->GetScalarPointer(column, dims[1] - 1 - row, 0));
            for (int c = 0; c < 3; ++c) image.rgb[3 * (static_cast<std::size_t>(row) * dims[0] + column) + c] = p[c];
        }
    }
    EXPECT_GE(components, 3);
    return image;
}

std::array<int, 3> to_bytes(const double rgb[3]) {
    return {static_cast<int>(std::lround(255 * rgb[0])), static_cast<int>(std::lround(255 * rgb[1])),
            static_cast<int>(std::lround(255 * rgb[2]))};
}

int distance(const std::array<int, 3>& a, const std::array<int, 3>& b) {
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

// Four particles at speeds 0, 1, 2 and 3 m/s over a fixed range [0, 3], h = 0.05.
Particles four_particles() {
    Particles p;
    p.resize(4);
    const double x[] = {0.25, 0.5, 0.75, 0.4}, y[] = {0.3, 0.55, 0.2, 0.85}, speed[] = {0.0, 1.0, 2.0, 3.0};
    for (std::size_t i = 0; i < 4; ++i) {
        p.x[i] = x[i];
        p.y[i] = y[i];
        p.vx[i] = speed[i];
        p.vy[i] = 0.0;
        p.rho[i] = 1000.0;
        p.id[i] = static_cast<std::int64_t>(i);
    }
    return p;
}

const FrameStyle four_style{ColorField::speed, {0.0, 3.0}, 400, 400, 0.05, "four particles", Domain{}};

// The frame as the run writes it: read back, encoded, written.
void write_frame(FrameRenderer& renderer, const fs::path& file) {
    RgbImage image;
    renderer.read_pixels(image);
    write_png(encode_png(image), file);
}

fs::path render_four(FrameRenderer& renderer) {
    renderer.render(four_particles(), 0.25);
    const fs::path file = scratch("four.png");
    write_frame(renderer, file);
    return file;
}

TEST(Render, PngFilesDecodeToTheirPixelsThroughAnotherDecoder) {
    // Noise and flat runs, at a size with odd rows, the noise too much for the encoder's first
    // guess of the output's size: our encoder writes, VTK's libpng reader reads.
    std::mt19937 random(5);
    RgbImage image(123, 77);
    std::vector<unsigned char> pixels;
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < 3 * image.width(); ++x) {
            const std::size_t k = pixels.size();
            pixels.push_back(y < image.height() / 2 ? static_cast<std::uint8_t>(random()) : static_cast<std::uint8_t>(k / 999));
            image.row(y)[x] = pixels.back();
        }
    }
    const fs::path file = scratch("noise.png");
    write_png(encode_png(image), file);
    const Image read = read_png(file);
    ASSERT_EQ(read.width, image.width());
    ASSERT_EQ(read.height, image.height());
    EXPECT_TRUE(read.rgb == pixels);
}

TEST(Render, FrameMatchesItsBaseline) {
    // The baseline, inspected by eye: a white frame, "four particles" over "t = 0.2500 s" top
    // left, a dark square outline (the walls) filling most of the left, four filled discs of
    // radius 0.025 m: dark purple at (0.25, 0.3), blue-teal at (0.5, 0.55), green at (0.75, 0.2),
    // yellow at (0.4, 0.85), and on the right a viridis colour bar titled "speed [m/s]" from 0 to 3.
    FrameRenderer renderer(four_style);
    const fs::path file = render_four(renderer);
    const fs::path baseline = fs::path(SPH_TEST_DATA_DIR) / "frame_four_particles.png";
    if (std::getenv("SPH_UPDATE_BASELINES") != nullptr) fs::copy_file(file, baseline, fs::copy_options::overwrite_existing);
    ASSERT_TRUE(fs::exists(baseline)) << "no baseline; SPH_UPDATE_BASELINES=1 writes one from " << file;
    vtkNew<vtkPNGReader> test_image, valid_image;
    test_image->SetFileName(file.c_str());
    valid_image->SetFileName(baseline.c_str());
    vtkNew<vtkImageDifference> difference;
    difference->SetInputConnection(test_image->GetOutputPort());
    difference->SetImageConnection(valid_image->GetOutputPort());
    difference->Update();
    // VTK's own regression tests accept a thresholded error up to 10 (vtkTesting's default).
    EXPECT_LE(difference->GetThresholdedError(), 10.0) << "compare " << file << " with " << baseline;
}

TEST(Render, ParticlesHaveTheirColourMapColourAndWallsAndBackgroundAreInPlace) {
    FrameRenderer renderer(four_style);
    const Image image = read_png(render_four(renderer));
    ASSERT_EQ(image.width, 400);
    ASSERT_EQ(image.height, 400);
    const Particles p = four_particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        double rgb[3];
        renderer.lookup_table()->GetColor(field_value(p, i, ColorField::speed), rgb);
        const auto [column, row] = renderer.pixel_of(p.x[i], p.y[i]);
        EXPECT_LE(distance(image.at(column, row), to_bytes(rgb)), 3) << "particle " << i;
    }
    const auto background = to_bytes(FrameRenderer::background.data());
    const auto wall = to_bytes(FrameRenderer::wall_colour.data());
    for (const auto& [x, y] : {std::pair{0.5, 0.05}, {0.9, 0.9}, {0.1, 0.6}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        EXPECT_LE(distance(image.at(column, row), background), 3) << "empty box at " << x << ", " << y;
    }
    for (const auto& [x, y] : {std::pair{0.0, 0.5}, {1.0, 0.5}, {0.5, 0.0}, {0.5, 1.0}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        EXPECT_LE(distance(image.at(column, row), wall), 40) << "wall at " << x << ", " << y;
    }
    const auto [outside_column, outside_row] = renderer.pixel_of(-0.02, 0.5);
    EXPECT_LE(distance(image.at(outside_column, outside_row), background), 3) << "outside the box";
}

TEST(Render, ParticlesSmallerThanAPixelAreDrawnAPixelOrTwoAcross) {
    // h = 0.001 on a 400 x 400 frame of the unit box: a disc of radius h / 2 would be a sixth of
    // a pixel. Each particle must still be seen in its colour, at its place, and be no larger
    // than the one-pixel radius of the floor.
    FrameStyle style = four_style;
    style.h = 0.001;
    FrameRenderer renderer(style);
    renderer.render(four_particles(), 0.0);
    const fs::path file = scratch("tiny.png");
    write_frame(renderer, file);
    const Image image = read_png(file);
    const Particles p = four_particles();
    const auto background = to_bytes(FrameRenderer::background.data());
    for (std::size_t i = 0; i < p.size(); ++i) {
        double rgb[3];
        renderer.lookup_table()->GetColor(field_value(p, i, ColorField::speed), rgb);
        const auto [column, row] = renderer.pixel_of(p.x[i], p.y[i]);
        int coloured = 0, other = 0;
        for (int dr = -3; dr <= 3; ++dr) {
            for (int dc = -3; dc <= 3; ++dc) {
                const auto pixel = image.at(column + dc, row + dr);
                if (distance(pixel, to_bytes(rgb)) <= 3) ++coloured;
                else if (distance(pixel, background) > 3) ++other;
            }
        }
        EXPECT_LE(distance(image.at(column, row), to_bytes(rgb)), 3) << "particle " << i;
        EXPECT_GE(coloured, 1) << "particle " << i;
        EXPECT_LE(coloured, 9) << "particle " << i;  // at most 3 x 3 pixels: two across, a row or column of slack
        EXPECT_EQ(other, 0) << "particle " << i;
    }
}

TEST(Render, AWideBoxIsFramedWholeWithItsWalls) {
    // [-1, 3] x [0, 1]: four times as wide as high, on a frame of the same aspect. The walls are
    // where the box is, particles inside it keep their colours, and the frame's edge is not the box.
    FrameStyle style = four_style;
    style.width = 800;
    style.height = 300;
    style.box = {-1.0, 3.0, 0.0, 1.0};
    FrameRenderer renderer(style);
    Particles p = four_particles();
    p.x = {-0.8, 0.5, 2.0, 2.9};
    renderer.render(p, 0.0);
    const fs::path file = scratch("wide.png");
    write_frame(renderer, file);
    const Image image = read_png(file);
    ASSERT_EQ(image.width, 800);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double rgb[3];
        renderer.lookup_table()->GetColor(field_value(p, i, ColorField::speed), rgb);
        const auto [column, row] = renderer.pixel_of(p.x[i], p.y[i]);
        EXPECT_LE(distance(image.at(column, row), to_bytes(rgb)), 3) << "particle " << i;
    }
    const auto wall = to_bytes(FrameRenderer::wall_colour.data());
    const auto background = to_bytes(FrameRenderer::background.data());
    for (const auto& [x, y] : {std::pair{-1.0, 0.5}, {3.0, 0.5}, {1.0, 0.0}, {1.0, 1.0}, {-0.5, 1.0}, {2.5, 0.0}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        ASSERT_TRUE(column >= 0 && column < image.width && row >= 0 && row < image.height) << x << ", " << y;
        EXPECT_LE(distance(image.at(column, row), wall), 40) << "wall at " << x << ", " << y;
    }
    for (const auto& [x, y] : {std::pair{1.0, 0.5}, {-1.05, 0.5}, {3.05, 0.5}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        EXPECT_LE(distance(image.at(column, row), background), 3) << "no wall at " << x << ", " << y;
    }
}

TEST(Render, EnergyPlotHasItsSizeAndThreeCurves) {
    std::vector<EnergySample> samples;
    for (int i = 0; i <= 500; ++i) {
        const double t = i * 0.002;
        const double kinetic = 50 * (1 - std::cos(6 * t)), potential = 120 - kinetic * 0.8;
        samples.push_back({t, kinetic, potential, kinetic + potential});
    }
    const fs::path file = scratch("energy.png");
    draw_energy_plot(samples, "test scene", 640, 480, file);
    const Image image = read_png(file);
    ASSERT_EQ(image.width, 640);
    ASSERT_EQ(image.height, 480);
    std::size_t not_white = 0;
    std::array<std::size_t, 3> curve_pixels{};
    for (int row = 0; row < image.height; ++row) {
        for (int column = 0; column < image.width; ++column) {
            const auto pixel = image.at(column, row);
            if (distance(pixel, {255, 255, 255}) > 10) ++not_white;
            for (int c = 0; c < 3; ++c) {
                const std::array<int, 3> want = {energy_curve_colours[c][0], energy_curve_colours[c][1],
                                                 energy_curve_colours[c][2]};
                if (distance(pixel, want) <= 25) ++curve_pixels[c];
            }
        }
    }
    EXPECT_GT(not_white, image.rgb.size() / 3 / 100) << "the plot is blank";
    for (int c = 0; c < 3; ++c) EXPECT_GT(curve_pixels[c], 300u) << "curve " << c << " missing";
}

TEST(Render, ChartsDrawUnbrokenLinesLogAxesAndMarkersWithoutADisplay) {
    // A flat line of 20,001 samples (drawn dashed when every sub-pixel step was stroked) must
    // cover every pixel column of the plot; points with markers on log axes keep their colours.
    Chart chart;
    chart.width = 640;
    chart.height = 480;
    Series flat{"flat", {}, {}, {200, 30, 30}, Series::line, Series::circle, 2.0f};
    Series rising{"rising", {}, {}, {30, 30, 200}, Series::line_and_points, Series::square, 2.0f};
    for (int i = 0; i <= 20000; ++i) {
        flat.x.push_back(1e-3 + i * 1e-4);
        flat.y.push_back(5.0);
    }
    for (int i = 0; i <= 10; ++i) {
        rising.x.push_back(std::pow(10.0, -3 + 0.3 * i));
        rising.y.push_back(std::pow(10.0, 0.2 * i));
    }
    Series crosses{"crosses", {0.01, 0.1}, {2.0, 20.0}, {30, 160, 30}, Series::points, Series::cross, 3.0f};
    chart.series = {flat, rising, crosses};
    chart.log_x = chart.log_y = true;
    const RgbImage image = draw_chart(chart);
    ASSERT_EQ(image.width(), 640);
    ASSERT_EQ(image.height(), 480);
    const auto pixel = [&](int column, int row) {
        const auto* p = image.pixel(column, row);
        return std::array<int, 3>{p[0], p[1], p[2]};
    };
    std::array<std::size_t, 3> found{};
    std::size_t flat_columns = 0;
    for (int column = 0; column < image.width(); ++column) {
        bool flat_here = false;
        for (int row = 0; row < image.height(); ++row) {
            for (std::size_t s = 0; s < 3; ++s) {
                const Colour& c = chart.series[s].colour;
                if (distance(pixel(column, row), {c[0], c[1], c[2]}) <= 20) {
                    ++found[s];
                    flat_here = flat_here || s == 0;
                }
            }
        }
        flat_columns += flat_here;
    }
    // The plot spans most of the width; the line from x = 0.001 to 2 covers about half its log
    // range, and the legend's sample adds a few columns.
    EXPECT_GT(flat_columns, static_cast<std::size_t>(image.width() / 4)) << "the flat line is broken";
    EXPECT_GT(found[1], 300u) << "the rising line and its squares";
    EXPECT_GT(found[2], 20u) << "the crosses";
}

TEST(Render, VtpReadsBackWithEveryArray) {
    std::mt19937_64 random(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Particles p;
    p.resize(500);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.x[i] = u(random);
        p.y[i] = u(random);
        p.vx[i] = u(random) - 0.5;
        p.vy[i] = u(random) - 0.5;
        p.rho[i] = 1000 + u(random);
        p.p[i] = 2000 * (p.rho[i] - 1000);
        p.id[i] = static_cast<std::int64_t>(i * 3);
    }
    const fs::path file = scratch("particles.vtp");
    write_vtp(p, file);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkPolyData* cloud = reader->GetOutput();
    ASSERT_EQ(cloud->GetNumberOfPoints(), 500);
    vtkPointData* data = cloud->GetPointData();
    for (const char* name : {"velocity", "speed", "density", "pressure", "id"}) ASSERT_NE(data->GetArray(name), nullptr) << name;
    for (vtkIdType i = 0; i < 500; ++i) {
        const auto k = static_cast<std::size_t>(i);
        double point[3];
        cloud->GetPoint(i, point);
        EXPECT_EQ(point[0], p.x[k]);
        EXPECT_EQ(point[1], p.y[k]);
        EXPECT_EQ(data->GetArray("velocity")->GetComponent(i, 0), p.vx[k]);
        EXPECT_EQ(data->GetArray("velocity")->GetComponent(i, 1), p.vy[k]);
        EXPECT_EQ(data->GetArray("speed")->GetComponent(i, 0), std::hypot(p.vx[k], p.vy[k]));
        EXPECT_EQ(data->GetArray("density")->GetComponent(i, 0), p.rho[k]);
        EXPECT_EQ(data->GetArray("pressure")->GetComponent(i, 0), p.p[k]);
        EXPECT_EQ(data->GetArray("id")->GetComponent(i, 0), static_cast<double>(p.id[k]));
    }
    // The file really is appended, raw and compressed, as asked.
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("format=\"appended\""), std::string::npos);
    EXPECT_NE(text.find("compressor=\"vtkLZ4DataCompressor\""), std::string::npos);
    EXPECT_NE(text.find("encoding=\"raw\""), std::string::npos);
}

TEST(Render, PvdListsEveryDatasetWithItsTime) {
    const fs::path file = scratch("series.pvd");
    PvdCollection pvd(file);
    for (int i = 0; i < 4; ++i) pvd.add(0.005 * i, "vtp/particles_00000" + std::to_string(i) + ".vtp");
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::regex dataset(R"rx(<DataSet timestep="([^"]+)" group="" part="0" file="([^"]+)"/>)rx");
    std::vector<double> times;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset); it != std::sregex_iterator(); ++it) {
        times.push_back(std::stod((*it)[1]));
        EXPECT_EQ((*it)[2], "vtp/particles_00000" + std::to_string(times.size() - 1) + ".vtp");
    }
    ASSERT_EQ(times.size(), 4u);
    EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
    EXPECT_EQ(times[3], 0.015);
}

#ifndef VTK_OPENGL_HAS_OSMESA
TEST(Render, ThePrivateXServerAdmitsOnlyClientsWithItsCookie) {
    if (rendering_mode.rfind("xvfb", 0) != 0) GTEST_SKIP() << "rendering with " << rendering_mode << ", not a private Xvfb";
    // This process presents the cookie from memory (its file is gone by now).
    Display* with_cookie = XOpenDisplay(nullptr);
    ASSERT_NE(with_cookie, nullptr);
    XCloseDisplay(with_cookie);
    // A client of another user knows no cookie: a child that forgets this one's and reads none.
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        XSetAuthorization(nullptr, 0, nullptr, 0);
        setenv("XAUTHORITY", "/dev/null", 1);
        Display* without = XOpenDisplay(nullptr);
        _exit(without == nullptr ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "the server let in a client without its cookie";
}
#endif

}  // namespace
}  // namespace sph::render

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
    // The same headless set-up as sph-vis: OSMesa, the display there is, or a private Xvfb.
    const auto display = sph::render::HeadlessDisplay::prepare(1024, 1024);
    std::printf("rendering with %s\n", display->mode().c_str());
    sph::render::rendering_mode = display->mode();
    return RUN_ALL_TESTS();
}
