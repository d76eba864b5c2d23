// Headless render checks: PNG files, the energy plot's curves, the .vtp series read back through
// VTK, the private X server (the frames' checks are in test_frames.cpp, the same executable).
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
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
#include "frame_checks.hpp"

#ifndef VTK_OPENGL_HAS_OSMESA
#include <sys/wait.h>
#include <unistd.h>
#include <X11/Xlib.h>
#endif

namespace sph::render {
namespace {

// How this process renders (HeadlessDisplay::mode), set by main.
std::string rendering_mode;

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

TEST(Render, TheStoredElasticEnergyIsAFourthCurveWhenSampled) {
    const auto elastic_pixels = [](bool sampled) {
        std::vector<EnergySample> samples;
        for (int i = 0; i <= 500; ++i) {
            const double t = i * 0.002, kinetic = 50 * (1 - std::cos(6 * t));
            samples.push_back({t, kinetic, 120 - kinetic, 120.0, sampled ? 30 + 20 * std::sin(9 * t) : std::nan("")});
        }
        const fs::path file = scratch("elastic.png");
        draw_energy_plot(samples, "test scene", 640, 360, file);
        const Image image = read_png(file);
        const std::array<int, 3> green = {energy_curve_colours[3][0], energy_curve_colours[3][1], energy_curve_colours[3][2]};
        std::size_t count = 0;
        for (int row = 0; row < image.height; ++row) {
            for (int column = 0; column < image.width; ++column) count += distance(image.at(column, row), green) <= 25;
        }
        return count;
    };
    EXPECT_GT(elastic_pixels(true), 300u);
    EXPECT_EQ(elastic_pixels(false), 0u);
}

TEST(Render, ASeriesOnTheRightAxisKeepsBothScalesReadable) {
    // A curve 10,000 times larger than another: on one shared axis the small one is a flat line
    // at the bottom; with the large one measured on the right-hand axis each spans the plot.
    const auto rows_spanned = [](bool right_axis) {
        Chart chart;
        chart.width = 640;
        chart.height = 360;
        chart.right_y_title = "large [J/m]";
        Series small{"small", {}, {}, {200, 30, 30}, Series::line, Series::circle, 2.0f};
        Series large{"large", {}, {}, {30, 30, 200}, Series::line, Series::circle, 2.0f, right_axis};
        for (int i = 0; i <= 400; ++i) {
            const double t = i * 0.01;
            small.x.push_back(t);
            small.y.push_back(1 + std::sin(3 * t));
            large.x.push_back(t);
            large.y.push_back(10000 * (1 + std::cos(2 * t)));
        }
        chart.series = {small, large};
        const RgbImage image = draw_chart(chart);
        std::array<int, 2> lowest{image.height(), image.height()}, highest{-1, -1};
        for (int row = 0; row < image.height(); ++row) {
            for (int column = 0; column < image.width() * 3 / 4; ++column) {  // left of the legend
                const auto* p = image.pixel(column, row);
                for (std::size_t s = 0; s < 2; ++s) {
                    const Colour& c = chart.series[s].colour;
                    if (distance({p[0], p[1], p[2]}, {c[0], c[1], c[2]}) <= 20) {
                        lowest[s] = std::min(lowest[s], row);
                        highest[s] = std::max(highest[s], row);
                    }
                }
            }
        }
        return std::array<int, 2>{highest[0] - lowest[0], highest[1] - lowest[1]};
    };
    const auto shared = rows_spanned(false), own = rows_spanned(true);
    EXPECT_LT(shared[0], 10) << "on a shared axis the small curve is flat";
    EXPECT_GT(own[0], 360 / 2) << "the small curve on the left axis";
    EXPECT_GT(own[1], 360 / 2) << "the large curve on the right axis";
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

TEST(Render, VtpReadsBackWithEveryArrayAndItsTime) {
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
    write_vtp(p, 0.30000000000000004, file);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkPolyData* cloud = reader->GetOutput();
    ASSERT_EQ(cloud->GetNumberOfPoints(), 500);
    // The file knows its time, to the bit.
    vtkDataArray* time = cloud->GetFieldData()->GetArray("TimeValue");
    ASSERT_NE(time, nullptr);
    ASSERT_EQ(time->GetNumberOfTuples(), 1);
    EXPECT_EQ(time->GetComponent(0, 0), 0.30000000000000004);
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
