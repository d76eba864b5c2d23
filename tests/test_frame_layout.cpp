// The frame layout: the box as large as the frame allows with its aspect kept, the caption right
// above it, the colour bar right of it and as tall, nothing left empty in a frame of the fitted
// height; and the frames' settings as the case and the command line give them.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/io/frame_layout.hpp"
#include "sph/io/run_config.hpp"

namespace sph {
namespace {

const Domain unit_box{}, tank{0.0, 3.0, 0.0, 1.0}, tower{0.0, 1.0, 0.0, 2.0}, channel{-1.0, 3.0, 0.0, 1.0};

// Everything drawn lies inside the frame, in its place: caption above the box, bar beside it.
void expect_in_place(const FrameLayout& l, int width, int height, const Domain& box) {
    EXPECT_NEAR(l.box.width / l.box.height, box.width() / box.height(), 1e-9) << "aspect";
    EXPECT_NEAR(l.box.width, l.pixels_per_metre * box.width(), 1e-9);
    EXPECT_GE(l.box.left, 0.0);
    EXPECT_GE(l.box.bottom, 0.0);
    EXPECT_LE(l.box.top(), height);
    if (!l.decorated) return;
    EXPECT_GT(l.clock_bottom, l.box.top());
    EXPECT_GT(l.title_bottom, l.clock_bottom);
    EXPECT_LE(l.title_bottom + 1.3 * l.text_size, height) << "the title is cut off";
    EXPECT_GT(l.bar.left, l.box.right());
    EXPECT_GT(l.labels_left, l.bar.right());
    EXPECT_LE(l.bar_title_right, width);
    EXPECT_GE(l.caption_left, 0.0);
    // Room on the clock's line for "t = 10.0000 s" and "density [kg/m³]" (30 characters of about
    // 0.55 of the text size) side by side.
    EXPECT_GE(l.bar_title_right - l.caption_left, 30 * 0.55 * l.text_size) << "the clock meets the bar's title";
    EXPECT_EQ(l.bar.bottom, l.box.bottom);
    EXPECT_EQ(l.bar.height, l.box.height);
}

TEST(FrameLayout, AFrameOfTheFittedHeightLeavesNoBandEmpty) {
    for (const Domain& box : {unit_box, tank, tower, channel}) {
        for (const int width : {320, 640, 1024, 1500, 1920}) {
            const int height = fitted_frame_height(width, box);
            SCOPED_TRACE(std::to_string(width) + " x " + std::to_string(height) + ", box " +
                         std::to_string(box.width()) + " x " + std::to_string(box.height()));
            EXPECT_EQ(height % 2, 0);
            const FrameLayout l = lay_out_frame(width, height, box);
            ASSERT_TRUE(l.decorated);
            expect_in_place(l, width, height, box);
            // The group (box, caption, bar) spans the frame but for its margins, both ways, to
            // the rounding of the height up to an even number of pixels.
            const double margin = l.box.left;
            EXPECT_NEAR(l.bar_title_right, width - margin, 1.0);
            const double caption_top = l.title_bottom + std::round(1.3 * l.text_size);
            EXPECT_NEAR(l.box.bottom, margin, 1.5);
            EXPECT_NEAR(height - caption_top, margin, 1.5);
        }
    }
}

TEST(FrameLayout, AFrameOfAnotherShapeCentresTheGroupInIt) {
    // The tank in a square frame: the width limits the box, the height left over is shared
    // above and below, not put between the caption and the box.
    const FrameLayout l = lay_out_frame(1024, 1024, tank);
    expect_in_place(l, 1024, 1024, tank);
    const double above = 1024 - (l.title_bottom + std::round(1.3 * l.text_size)), below = l.box.bottom;
    EXPECT_NEAR(above, below, 1.0);
    EXPECT_GT(below, 200.0);
    EXPECT_LT(l.clock_bottom - l.box.top(), l.text_size);  // the caption sits right on the box
    // The tower in a wide frame: the height limits it, the width left over is shared.
    const FrameLayout t = lay_out_frame(1600, 600, tower);
    expect_in_place(t, 1600, 600, tower);
    EXPECT_NEAR(t.caption_left, 1600 - t.bar_title_right, 1.0);
}

TEST(FrameLayout, AVeryWideOrTallBoxKeepsItsCaptionAndBarAtTheDefaultHeight) {
    for (const Domain& box : {Domain{0.0, 40.0, 0.0, 1.0}, Domain{0.0, 200.0, 0.0, 1.0}, Domain{0.0, 1.0, 0.0, 30.0}}) {
        for (const int width : {400, 1024}) {
            const int height = fitted_frame_height(width, box);
            SCOPED_TRACE(std::to_string(width) + " x " + std::to_string(height));
            const FrameLayout l = lay_out_frame(width, height, box);
            EXPECT_TRUE(l.decorated);
            expect_in_place(l, width, height, box);
        }
    }
    // A narrow column in a square frame: the caption's line is wider than the box and its bar.
    const Domain column{0.0, 0.08, 0.0, 2.0};
    const FrameLayout l = lay_out_frame(1024, 1024, column);
    EXPECT_TRUE(l.decorated);
    expect_in_place(l, 1024, 1024, column);
    EXPECT_LT(l.caption_left, l.box.left);
    EXPECT_EQ(fitted_frame_height(8192, Domain{0.0, 1.0, 0.0, 1e6}), 8192);  // no overflow: the largest height
}

TEST(FrameLayout, AThumbnailShowsTheBoxAlone) {
    const FrameLayout l = lay_out_frame(64, 64, unit_box);
    EXPECT_FALSE(l.decorated);
    expect_in_place(l, 64, 64, unit_box);
    EXPECT_GT(l.box.width, 56.0);
    const int height = fitted_frame_height(48, tank);
    EXPECT_LE(height, 24);
    EXPECT_FALSE(lay_out_frame(48, height, tank).decorated);
}

TEST(FrameLayout, TheFrameSizeIsAsGivenOrAsTallAsTheBoxNeeds) {
    const auto visuals = [](const std::vector<std::string>& args) {
        std::vector<std::string> all = {"--case", "wave-tank"};
        all.insert(all.end(), args.begin(), args.end());
        return load_run_config(all).scene.visuals;
    };
    const Visuals given = visuals({"--frame-size", "640x480"});
    EXPECT_EQ(given.width, 640);
    EXPECT_EQ(given.height, 480);
    const Visuals fitted = visuals({"--frame-size", "800"});
    EXPECT_EQ(fitted.width, 800);
    EXPECT_EQ(fitted.height, fitted_frame_height(800, tank));
    const Visuals by_default = load_run_config({"--case", "block-drop"}).scene.visuals;
    EXPECT_EQ(by_default.width, 1024);
    EXPECT_EQ(by_default.height, fitted_frame_height(1024, unit_box));
    for (const char* bad : {"800x", "x600", "800x600x2", "wide"}) {
        try {
            visuals({"--frame-size", bad});
            ADD_FAILURE() << bad << " was accepted";
        } catch (const ConfigError& error) {
            EXPECT_NE(std::string(error.what()).find("frame-size"), std::string::npos) << error.what();
        }
    }
}

TEST(FrameLayout, TheColourMapAndAntialiasingAreChosenByKeyOrOption) {
    const Visuals visuals = load_run_config({"--case", "block-drop", "--colormap", "inferno", "--antialias", "true"}).scene.visuals;
    EXPECT_EQ(visuals.colormap, ColorMap::inferno);
    EXPECT_TRUE(visuals.antialias);
    const Visuals defaults = load_run_config({"--case", "block-drop"}).scene.visuals;
    EXPECT_EQ(defaults.colormap, ColorMap::viridis);
    EXPECT_FALSE(defaults.antialias);
    try {
        load_run_config({"--case", "block-drop", "--colormap", "jet"});
        ADD_FAILURE() << "jet was accepted";
    } catch (const ConfigError& error) {
        EXPECT_NE(std::string(error.what()).find("viridis"), std::string::npos) << error.what();
    }
}

}  // namespace
}  // namespace sph
