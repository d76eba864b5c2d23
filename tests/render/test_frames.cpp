// The frames: against a baseline image and their own colour map, the walls where resting
// particles meet them, the colour bar and the values beyond its range.
#include <gtest/gtest.h>

#include <vtkImageDifference.h>
#include <vtkLookupTable.h>

#include <algorithm>
#include <cstdlib>
#include <tuple>

#include "sph/model/boundary_particles.hpp"
#include "sph/render/colour_map.hpp"
#include "sph/render/frame_renderer.hpp"
#include "sph/render/nice_scale.hpp"
#include "frame_checks.hpp"

namespace sph::render {
namespace {

TEST(Render, FrameMatchesItsBaseline) {
    // The baseline, inspected by eye: a white frame, "four particles" over "t = 0.2500 s" above
    // the box's top left corner, the walls a dark band h/2 wide inside the square box, four
    // filled discs of radius 0.025 m: dark purple at (0.25, 0.3), blue-teal at (0.5, 0.55), green
    // at (0.75, 0.2), yellow at (0.4, 0.85); right of the box and as tall, a viridis strip with
    // ticks labelled 0.0 to 3.0 every 0.5, a crimson above-range swatch at its top, and the
    // title "speed [m/s]" over it.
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

// Each of the four particles has its colour map's colour at its centre.
void expect_four_in_their_colours(const FrameRenderer& renderer, const Image& image) {
    const Particles p = four_particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        double rgb[3];
        renderer.lookup_table()->GetColor(field_value(p, i, ColorField::speed), rgb);
        const auto [column, row] = renderer.pixel_of(p.x[i], p.y[i]);
        EXPECT_LE(distance(image.at(column, row), to_bytes(rgb)), 3) << "particle " << i;
    }
}

TEST(Render, ParticlesHaveTheirColourMapColourAndWallsAndBackgroundAreInPlace) {
    FrameRenderer renderer(four_style);
    const Image image = read_png(render_four(renderer));
    ASSERT_EQ(image.width, 400);
    ASSERT_EQ(image.height, 400);
    expect_four_in_their_colours(renderer, image);
    const auto background = to_bytes(FrameRenderer::background.data());
    const auto wall = to_bytes(FrameRenderer::wall_colour.data());
    for (const auto& [x, y] : {std::pair{0.5, 0.05}, {0.9, 0.9}, {0.1, 0.6}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        EXPECT_LE(distance(image.at(column, row), background), 3) << "empty box at " << x << ", " << y;
    }
    // The walls lie along the box's sides, in the band a resting particle's disc cannot enter
    // (its centre stops h from the side): a quarter of h inside is wall.
    const double in = four_style.h / 4;
    for (const auto& [x, y] : {std::pair{in, 0.5}, {1.0 - in, 0.5}, {0.5, in}, {0.5, 1.0 - in}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        EXPECT_LE(distance(image.at(column, row), wall), 40) << "wall at " << x << ", " << y;
    }
    const auto [outside_column, outside_row] = renderer.pixel_of(-0.02, 0.5);
    EXPECT_LE(distance(image.at(outside_column, outside_row), background), 3) << "outside the box";
}

TEST(Render, WallsOfDummyParticlesAreGreyDiscsRoundTheBoxInsideTheWallsBand) {
    // Three layers of the spacing h on and outside the unit box's sides (boundary_particles.hpp):
    // the frame shows them, and the walls' band lies outside their outer discs.
    FrameStyle style = four_style;
    const BoundaryParticles walls(style.box, style.h, 2.6 * style.h, false);
    for (std::size_t k = 0; k < walls.size(); ++k) style.wall_particles.push_back({walls.x()[k], walls.y()[k]});
    FrameRenderer renderer(style);
    const Image image = read_png(render_four(renderer));
    const auto grey = to_bytes(FrameRenderer::wall_particle_colour.data());
    for (std::size_t k = 0; k < walls.size(); k += 7) {
        const auto [column, row] = renderer.pixel_of(walls.x()[k], walls.y()[k]);
        EXPECT_LE(distance(image.at(column, row), grey), 3) << "wall particle at " << walls.x()[k] << ", " << walls.y()[k];
    }
    // The outermost layer lies two spacings outside the box; its discs reach half a spacing beyond.
    const auto wall = to_bytes(FrameRenderer::wall_colour.data());
    const auto [band_column, band_row] = renderer.pixel_of(-2.5 * style.h - 1.0 / renderer.layout().pixels_per_metre, 0.5);
    EXPECT_LE(distance(image.at(band_column, band_row), wall), 40) << "the walls' band";
    expect_four_in_their_colours(renderer, image);
    const auto [inside_column, inside_row] = renderer.pixel_of(0.5, 0.05 + 0.5 * style.h);
    EXPECT_LE(distance(image.at(inside_column, inside_row), to_bytes(FrameRenderer::background.data())), 3)
        << "the fluid's side of the wall surface";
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
    const double in = style.h / 4;
    for (const auto& [x, y] :
         {std::pair{-1.0 + in, 0.5}, {3.0 - in, 0.5}, {1.0, in}, {1.0, 1.0 - in}, {-0.5, 1.0 - in}, {2.5, in}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        ASSERT_TRUE(column >= 0 && column < image.width && row >= 0 && row < image.height) << x << ", " << y;
        EXPECT_LE(distance(image.at(column, row), wall), 40) << "wall at " << x << ", " << y;
    }
    for (const auto& [x, y] : {std::pair{1.0, 0.5}, {-1.05, 0.5}, {3.05, 0.5}}) {
        const auto [column, row] = renderer.pixel_of(x, y);
        EXPECT_LE(distance(image.at(column, row), background), 3) << "no wall at " << x << ", " << y;
    }
}

TEST(Render, AParticleRestingOnAWallTouchesTheDrawnWall) {
    // Walls clamp a particle's centre h from the box's side (model.md), and its disc has radius
    // h / 2: between the disc and the wall there must be no background, along the floor and the
    // left wall.
    FrameStyle style = four_style;
    const double h = style.h;
    std::vector<std::array<double, 2>> at;
    for (int i = 1; i * h < 1.0 - h / 2; ++i) at.push_back({i * h, h});
    for (int j = 2; j * h < 1.0 - h / 2; ++j) at.push_back({h, j * h});
    Particles p;
    p.resize(at.size());
    for (std::size_t i = 0; i < at.size(); ++i) {
        p.x[i] = at[i][0];
        p.y[i] = at[i][1];
        p.vx[i] = p.vy[i] = 0.0;
        p.rho[i] = 1000.0;
        p.id[i] = static_cast<std::int64_t>(i);
    }
    FrameRenderer renderer(style);
    renderer.render(p, 0.0);
    const fs::path file = scratch("resting.png");
    write_frame(renderer, file);
    const Image image = read_png(file);
    double rgb[3];
    renderer.lookup_table()->GetColor(0.0, rgb);
    const auto particle = to_bytes(rgb), wall = to_bytes(FrameRenderer::wall_colour.data());
    const auto background = to_bytes(FrameRenderer::background.data());
    for (std::size_t i = 0; i < p.size(); ++i) {
        const bool on_floor = p.y[i] == h;
        const auto [column, row] = renderer.pixel_of(p.x[i], p.y[i]);
        const auto [edge_column, edge_row] = renderer.pixel_of(on_floor ? p.x[i] : 0.0, on_floor ? 0.0 : p.y[i]);
        int walls = 0;
        for (int k = 0;; ++k) {  // from the centre towards the side, until the box's edge
            const int c = on_floor ? column : column - k, r = on_floor ? row + k : row;
            if (on_floor ? r > edge_row : c < edge_column) break;
            const auto pixel = image.at(c, r);
            EXPECT_GT(distance(pixel, background), 3) << "a gap at particle " << i << ", " << k << " pixels out";
            walls += distance(pixel, wall) <= 40;
            if (distance(pixel, wall) > 40) {
                EXPECT_LE(distance(pixel, particle), 3) << "particle " << i;
            }
        }
        EXPECT_GT(walls, 0) << "no wall below or beside particle " << i;
    }
}

TEST(Render, ValuesBeyondTheRangeHaveTheirOwnColoursAndAreCounted) {
    // Speeds 0, 1, 2 and 3 m/s over [0.5, 2.5]: the slowest in the below-range colour, the
    // fastest in the above-range one, the two inside in the map's colours.
    FrameStyle style = four_style;
    style.range = {0.5, 2.5};
    FrameRenderer renderer(style);
    const Particles p = four_particles();
    const FrameValues values = renderer.render(p, 0.0);
    EXPECT_EQ(values.below, 1);
    EXPECT_EQ(values.above, 1);
    EXPECT_EQ(values.lowest, 0.0);
    EXPECT_EQ(values.highest, 3.0);
    const fs::path file = scratch("beyond.png");
    write_frame(renderer, file);
    const Image image = read_png(file);
    const auto below = below_range_colour(style.map), above = above_range_colour(style.map);
    const std::array<std::array<int, 3>, 4> expected = {to_bytes(below.data()), {}, {}, to_bytes(above.data())};
    for (std::size_t i = 0; i < p.size(); ++i) {
        std::array<int, 3> want = expected[i];
        if (i == 1 || i == 2) {
            double rgb[3];
            renderer.lookup_table()->GetColor(field_value(p, i, style.field), rgb);
            want = to_bytes(rgb);
        }
        const auto [column, row] = renderer.pixel_of(p.x[i], p.y[i]);
        EXPECT_LE(distance(image.at(column, row), want), 3) << "particle " << i;
    }
    // Neither is a colour of the map.
    for (const auto& beyond : {below, above}) {
        int nearest = 255;
        for (int k = 0; k < 256; ++k) {
            double rgb[4];
            renderer.lookup_table()->GetTableValue(k, rgb);
            nearest = std::min(nearest, distance(to_bytes(rgb), to_bytes(beyond.data())));
        }
        EXPECT_GT(nearest, 60) << "an out-of-range colour close to the map's";  // of 255, in some channel
    }
}

TEST(Render, TheColourBarIsAsTallAsTheBoxAndShowsTheMapAtItsLabelledTicks) {
    FrameStyle style = four_style;
    style.width = 640;
    style.height = 600;
    style.range = {0.0, 3.5};
    FrameRenderer renderer(style);
    renderer.render(four_particles(), 0.0);
    const fs::path file = scratch("bar.png");
    write_frame(renderer, file);
    const Image image = read_png(file);
    const FrameLayout& layout = renderer.layout();
    const PixelBox strip = renderer.colour_strip();
    // Rows from the top of the image for heights counted from the bottom.
    const auto row_of = [&](double y) { return style.height - 1 - static_cast<int>(std::floor(y)); };
    const int middle = static_cast<int>(strip.left + strip.width / 2);
    EXPECT_EQ(layout.bar.bottom, layout.box.bottom);
    EXPECT_EQ(layout.bar.top(), layout.box.top());
    EXPECT_EQ(strip.bottom, layout.box.bottom);  // speeds: no below-range swatch
    const auto above = to_bytes(above_range_colour(style.map).data());
    EXPECT_LE(distance(image.at(middle, row_of(layout.bar.top() - 2)), above), 3) << "the above-range swatch";
    const NiceScale scale = nice_scale(0.0, 3.5, 5, false);
    ASSERT_EQ(scale.labels.front(), "0.0");
    ASSERT_EQ(scale.labels.back(), "3.5");
    for (std::size_t k = 0; k < scale.ticks.size(); ++k) {
        const double v = scale.ticks[k];
        // Just inside the strip at the ends, where the table's first and last entries are.
        const double y = std::clamp(strip.bottom + strip.height * v / 3.5, strip.bottom + 1, strip.top() - 1);
        double rgb[3];
        renderer.lookup_table()->GetColor(std::clamp(v, 0.0, 3.5 - 1e-9), rgb);
        EXPECT_LE(distance(image.at(middle, row_of(y)), to_bytes(rgb)), 4) << "the strip at " << v;
        // The label's ink beside its tick, on the tick's row.
        int ink = 0;
        for (int c = static_cast<int>(layout.labels_left); c < static_cast<int>(layout.labels_left) + 2 * layout.text_size; ++c) {
            ink += distance(image.at(c, row_of(strip.bottom + strip.height * v / 3.5)), {255, 255, 255}) > 100;
        }
        EXPECT_GT(ink, 0) << "no label beside the tick at " << v;
    }
}

TEST(Render, ColourMapsHaveTheirPublishedEnds) {
    // viridis and inferno: the first and last entries of matplotlib's tables; coolwarm: the end
    // colours of Moreland (2009); grey: rising.
    const auto ends = [](ColorMap map) {
        vtkLookupTable* table = make_lookup_table(map, {0.0, 1.0});
        std::array<double, 4> first{}, last{};
        table->GetTableValue(0, first.data());
        table->GetTableValue(255, last.data());
        const auto entries = table->GetNumberOfTableValues();
        table->Delete();
        EXPECT_EQ(entries, 256);
        return std::pair{first, last};
    };
    const auto expect_near = [](const std::array<double, 4>& got, std::array<double, 3> want, const char* what) {
        // The table keeps its colours in bytes.
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 0.5 / 255 + 1e-9) << what << " channel " << c;
    };
    auto [first, last] = ends(ColorMap::viridis);
    expect_near(first, {0.267004, 0.004874, 0.329415}, "viridis first");
    expect_near(last, {0.993248, 0.906157, 0.143936}, "viridis last");
    std::tie(first, last) = ends(ColorMap::inferno);
    expect_near(first, {0.001462, 0.000466, 0.013866}, "inferno first");
    expect_near(last, {0.988362, 0.998364, 0.644924}, "inferno last");
    std::tie(first, last) = ends(ColorMap::coolwarm);
    expect_near(first, {0.230, 0.299, 0.754}, "coolwarm first");
    expect_near(last, {0.706, 0.016, 0.150}, "coolwarm last");
    std::tie(first, last) = ends(ColorMap::grey);
    EXPECT_LT(first[0], last[0]);
    EXPECT_EQ(first[0], first[1]);
}

TEST(Render, NiceScalesTickAtOneTwoOrFiveTimesAPowerOfTen) {
    // Widened, the range grows to the ticks around it; not widened, ticks stay inside.
    const NiceScale speed = nice_scale(0.0, 3.4, 5, true);
    EXPECT_EQ(speed.lo, 0.0);
    EXPECT_EQ(speed.hi, 3.5);
    EXPECT_EQ(speed.labels, (std::vector<std::string>{"0.0", "0.5", "1.0", "1.5", "2.0", "2.5", "3.0", "3.5"}));
    const NiceScale density = nice_scale(963.0, 1074.0, 5, true);
    EXPECT_EQ(density.lo, 960.0);
    EXPECT_EQ(density.hi, 1080.0);
    EXPECT_EQ(density.labels.front(), "960");
    const NiceScale inside = nice_scale(0.3, 2.7, 5, false);
    EXPECT_EQ(inside.lo, 0.3);
    EXPECT_EQ(inside.hi, 2.7);
    EXPECT_EQ(inside.labels, (std::vector<std::string>{"0.5", "1.0", "1.5", "2.0", "2.5"}));
    const NiceScale pressure = nice_scale(-2.4e5, 4.8e5, 5, true);
    EXPECT_EQ(pressure.ticks.front(), -3e5);
    EXPECT_EQ(pressure.labels.back(), "5e+05");
    for (const NiceScale& scale : {speed, density, inside, pressure}) {
        const double step = scale.ticks[1] - scale.ticks[0];
        const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
        EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9)
            << step;
    }
}

}  // namespace
}  // namespace sph::render
