// sph-vis with frames, stopped and continued: a restart that gives the frames of an uninterrupted
// run, SIGTERM during frames and during ffmpeg, a full disk, and an X server lost mid-run.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <utility>

#include "../command.hpp"
#include "run_files.hpp"
#include "sph/io/text.hpp"
#include "sph/render/headless_display.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::not_whole;
using sph::testing::read_file;
using sph::testing::Result;
using sph::testing::running;

using sph::testing::RenderCli;

TEST_F(RenderCli, ARestartContinuesTheFramesSeriesAndPlotAsIfNeverStopped) {
    // Stopped at t = 0.123 (a checkpoint of its final state), continued to 0.3, against a run to
    // 0.3 in one go: every file the same bytes, numbering and .pvd entries included. Step 1230 is
    // not a multiple of the frame interval, so the first part also ends with a frame of its own
    // (frame 25), which the continued run replaces by that of step 1250, as the whole run has it.
    // energy.png has its fourth curve, the elastic energy, which the checkpoint keeps too.
    const std::vector<std::string> scene = {"--case",    "block-drop", "--frame-every",         "50",   "--frame-size",
                                            "200x200",   "--quiet",    "--plot-elastic-energy", "true", "--outputs",
                                            "energy",    "positions",  "energy-plot",           "vtp",  "frames",
                                            "diagnostics", "--color-range", "0", "2"};
    const auto with = [&scene](std::vector<std::string> more) {
        more.insert(more.begin(), scene.begin(), scene.end());
        return more;
    };
    const fs::path whole = dir_ / "whole", part = dir_ / "part";
    ASSERT_EQ(run(SPH_VIS_EXECUTABLE, with({"--T", "0.3", "--output", whole.string()})).exit_code, 0);
    Result result = run(SPH_VIS_EXECUTABLE, with({"--T", "0.123", "--checkpoint-every", "500", "--output", part.string()}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    result = run(SPH_VIS_EXECUTABLE, with({"--T", "0.3", "--restart", part.string()}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(whole)) {
        if (entry.is_regular_file()) files.push_back(fs::relative(entry.path(), whole));
    }
    // 61 frames and .vtp files at steps 0, 50, ..., 3000; box.vtp, diagnostics.csv
    EXPECT_EQ(files.size(), 8u + 2u * 61u);
    const auto rendering_of = [](const fs::path& dir) { return nlohmann::json::parse(read_file(dir / "run.json"))["rendering"]; };
    const auto one_go = rendering_of(whole), continued = rendering_of(part);
    bool shown = false;
    for (const fs::path& file : files) {
        if (file == "run.json" || file == ".sph-vis.lock") continue;
        const std::string differs = sph::testing::difference(whole, part, file);
        EXPECT_EQ(differs, "") << "rendered on " << one_go["mode"] << " in one go, " << continued["mode"] << " continued";
        // The first pair of frames that differ, into the log: where the test ran, its folder
        // may be gone by the time someone looks.
        if (!differs.empty() && file.extension() == ".png" && !std::exchange(shown, true)) {
            for (const fs::path& dir : {whole, part}) {
                ADD_FAILURE() << (dir / file) << " in base64: " << run("base64", {"-w0", (dir / file).string()}).out;
            }
        }
    }
    // What the frames showed beyond the range counts the frames before the restart too.
    EXPECT_GT(one_go["frames_out_of_colour_range"].get<double>(), 0.0);
    for (const char* key : {"frames_out_of_colour_range", "most_particles_above_colour_range", "highest_colour_value"}) {
        EXPECT_EQ(one_go[key], continued[key]) << key;
    }
}

TEST_F(RenderCli, AFullDiskIsOneLineExit1AndLeavesEveryFileWholeOrAbsent) {
    // A disk that another program fills once the run has started: what is left free is 16 KiB
    // (full before the first frame) to 3 MiB (full near the end), 1.5 times more each time, so
    // that the files the run writes meet the full disk at different moments.
    const std::vector<std::string> run_args = {"--case",       "block-drop", "--T",    "0.2", "--frame-every", "50",
                                               "--frame-size", "64x64",      "--checkpoint-every", "500", "--quiet"};
    int failed = 0;
    for (std::size_t left = 16 << 10; left <= 3 << 20; left = left * 3 / 2 / 4096 * 4096) {
        const fs::path disk = dir_ / ("disk-" + std::to_string(left));
        sph::testing::SmallFilesystem small(disk, 8 << 20);
        if (!small.mounted()) GTEST_SKIP() << "cannot mount a small file system here: " << small.error();
        const fs::path out = disk / "out";
        std::string command = SPH_VIS_EXECUTABLE;
        for (const auto& word : run_args) {
            command += ' ';
            command += word;
        }
        command += " --output " + sph::shell_quoted(out.string());
        const std::string report = sph::shell_quoted((out / "run.json").string());
        const std::string filler = sph::shell_quoted((disk / "filler").string());
        // The filler takes all the free space but `left` bytes, as soon as run.json says the run began.
        const Result result = run(
            "sh", {"-c", command + " & run=$!; i=0; until [ -e " + report + " ] || [ $i -ge 4000 ]; do sleep 0.005; i=$((i+1)); done; free=$(( $(stat -f -c '%a*%S' " +
                             sph::shell_quoted(disk.string()) + ") )); head -c $(( free - " + std::to_string(left) +
                             " )) /dev/zero > " + filler + " 2>/dev/null; wait $run"});
        if (result.exit_code != 0) {
            ++failed;
            EXPECT_EQ(result.exit_code, 1) << left << ": " << result.err;
            EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << left << ": more than one line: " << result.err;
            EXPECT_EQ(result.err.rfind("sph-vis: " + out.string() + "/", 0), 0u) << left << ": " << result.err;
            EXPECT_NE(result.err.find("write failed"), std::string::npos) << left << ": " << result.err;
        }
        for (const auto& entry : fs::recursive_directory_iterator(out)) {
            if (!entry.is_regular_file()) continue;
            EXPECT_EQ(not_whole(entry.path()), "") << left << ": " << fs::relative(entry.path(), out);
        }
    }
    EXPECT_GE(failed, 10) << "the disks were not full enough";
}

TEST_F(RenderCli, ARunThatCannotFitOnTheDiskIsRefusedBeforeItStarts) {
    const fs::path disk = dir_ / "disk";
    sph::testing::SmallFilesystem small(disk, 64 << 10);
    if (!small.mounted()) GTEST_SKIP() << "cannot mount a small file system here: " << small.error();
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", "block-drop", "--T", "0.2", "--frame-every", "50",
                                                   "--output", (disk / "out").string()});
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_NE(result.err.find("the run would write about"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("free for " + (disk / "out").string()), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(disk / "out"));
}

TEST_F(RenderCli, SigtermDuringFramesStopsWithACheckpointAndTheRestartGivesTheSameFrames) {
    const std::vector<std::string> scene = {"--case", "block-drop", "--frame-every", "50", "--frame-size", "96x96",
                                            "--quiet"};
    const auto command = [&scene](std::vector<std::string> more) {
        std::string line = SPH_VIS_EXECUTABLE;
        more.insert(more.begin(), scene.begin(), scene.end());
        for (const auto& word : more) {
            line += ' ';  // in two steps: GCC 12 warns falsely (-Wrestrict) on " " + string
            line += sph::shell_quoted(word);
        }
        return line;
    };
    const fs::path part = dir_ / "part", whole = dir_ / "whole";
    const Result stopped = run("sh", {"-c", sph::testing::sigterm_once_written(
                                                command({"--T", "50", "--output", part.string()}), part / "energy.txt")});
    ASSERT_NE(stopped.err.find("exit=5"), std::string::npos) << stopped.err;
    const auto report = nlohmann::json::parse(read_file(part / "run.json"));
    EXPECT_EQ(report["outcome"], "interrupted");
    const long server = static_cast<long>(report["rendering"]["xvfb_pid"].get<double>());
    if (server > 0) {
        EXPECT_FALSE(running(server)) << "the run's Xvfb outlived it";
    }
    char T[32];
    std::snprintf(T, sizeof T, "%.4f", report["simulated_time_s"].get<double>() + 0.2);
    ASSERT_EQ(run("sh", {"-c", command({"--T", T, "--restart", part.string()})}).exit_code, 0);
    ASSERT_EQ(run("sh", {"-c", command({"--T", T, "--output", whole.string()})}).exit_code, 0);
    std::size_t compared = 0;
    for (const auto& entry : fs::recursive_directory_iterator(whole)) {
        const fs::path file = fs::relative(entry.path(), whole);
        if (!entry.is_regular_file() || file == "run.json" || file == ".sph-vis.lock") continue;
        EXPECT_EQ(sph::testing::difference(whole, part, file), "");
        ++compared;
    }
    EXPECT_GT(compared, 10u);
}

TEST_F(RenderCli, SigtermWhileFfmpegRunsStopsItAndLeavesNoMovie) {
    if (sph::render::find_program("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not installed";
    const fs::path out = dir_ / "movie";
    // Many frames, so that ffmpeg works long enough to be caught at it.
    const std::string start = std::string(SPH_VIS_EXECUTABLE) +
                              " --case block-drop --T 0.6 --frame-every 5 --frame-size 256x256 --quiet --movie"
                              " --outputs frames --output " + sph::shell_quoted(out.string());
    const Result result = run(
        "sh", {"-c", start + " & run=$!; i=0; until pgrep -P $run ffmpeg >/dev/null || [ $i -ge 1200 ]; do "
                             "sleep 0.02; i=$((i+1)); done; movie=$(pgrep -P $run ffmpeg); kill -TERM $run; wait $run; "
                             "echo exit=$? >&2; sleep 0.2; if [ -n \"$movie\" ] && kill -0 $movie 2>/dev/null; then "
                             "echo ffmpeg-survived >&2; fi; echo caught=${movie:-none} >&2"});
    if (result.err.find("caught=none") != std::string::npos) GTEST_SKIP() << "ffmpeg ended before it was caught";
    EXPECT_NE(result.err.find("exit=1"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("--movie: stopped by a signal; no movie.mp4"), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find("ffmpeg-survived"), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(out / "movie.mp4"));
}

TEST_F(RenderCli, AnXvfbLostMidRunStopsLikeAFailedWriteAndKeepsTheStateItReached) {
    const char* display = std::getenv("DISPLAY");
    if (display != nullptr && *display != '\0') GTEST_SKIP() << "frames go to the display " << display << ", not to an Xvfb";
    const fs::path out = dir_ / "lost", whole = dir_ / "whole";
    // The run's own Xvfb (its child) killed once frame 60 (step 1200) is written, while frames
    // are being written, in a run without periodic checkpoints: the run must stop with one line
    // and exit 1, not hang and not print Xlib's "X connection broken", and keep its state.
    const std::string scene = " --case block-drop --frame-every 20 --frame-size 128x128 --quiet";
    const std::string start = std::string(SPH_VIS_EXECUTABLE) + scene + " --T 20 --output " + sph::shell_quoted(out.string());
    const std::string frames = sph::shell_quoted((out / "frames" / "frame_000060.png").string());
    const Result result = run(
        "sh", {"-c", "timeout 120 " + start + " & run=$!; i=0; until [ -e " + frames + " ] || [ $i -ge 600 ]; do "
                     "sleep 0.05; i=$((i+1)); done; pkill -TERM -f 'Xvfb :' -P $(pgrep -P $run -d, || echo $run); "
                     "wait $run; echo exit=$? >&2"});
    EXPECT_NE(result.err.find("exit=1"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("went away during the run"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("continue with --restart"), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 2) << "one line and the exit code: " << result.err;
    for (const auto& entry : fs::recursive_directory_iterator(out)) {
        if (entry.is_regular_file()) {
            EXPECT_EQ(not_whole(entry.path()), "") << fs::relative(entry.path(), out);
        }
    }
    ASSERT_TRUE(fs::exists(out / "checkpoint" / "state.ckpt"));
    const auto report = nlohmann::json::parse(read_file(out / "run.json"));
    EXPECT_EQ(report["outcome"], "failed");
    EXPECT_NE(report["failure"].get<std::string>().find("went away during the run"), std::string::npos);

    // With a display again, the restart goes on from the state the run reached: energy.txt as if
    // never stopped, and the series numbered on without a gap from the last whole frame.
    char T[32];
    std::snprintf(T, sizeof T, "%.4f", report["simulated_time_s"].get<double>() + 0.05);
    const Result restarted = run("sh", {"-c", std::string(SPH_VIS_EXECUTABLE) + scene + " --T " + T + " --restart " +
                                                  sph::shell_quoted(out.string())});
    ASSERT_EQ(restarted.exit_code, 0) << restarted.err;
    ASSERT_EQ(run("sh", {"-c", std::string(SPH_VIS_EXECUTABLE) + " --case block-drop --quiet --outputs energy --T " + T +
                                   " --output " + sph::shell_quoted(whole.string())})
                  .exit_code,
              0);
    EXPECT_TRUE(read_file(out / "energy.txt") == read_file(whole / "energy.txt")) << "energy.txt differs";
    const std::size_t frame_count = sph::testing::count_files(out / "frames", std::regex(R"(frame_\d{6}\.png)"));
    EXPECT_GT(frame_count, 61u);
    for (std::size_t k = 0; k < frame_count; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06zu.png", k);
        EXPECT_TRUE(fs::exists(out / "frames" / name)) << name << " is missing";
    }
    EXPECT_EQ(sph::testing::count_files(out / "vtp", std::regex(R"(particles_\d{6}\.vtp)")), frame_count);
    const std::string pvd = read_file(out / "particles.pvd");
    std::size_t entries = 0;
    for (std::size_t at = pvd.find("part=\"0\""); at != std::string::npos; at = pvd.find("part=\"0\"", at + 1)) ++entries;
    EXPECT_EQ(entries, frame_count);
}

}  // namespace
