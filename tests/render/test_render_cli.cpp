// sph-vis with frames, as a user runs it: the expected files from a 2-rank run, a movie through
// ffmpeg, no X server left behind, and a clear refusal when there is no way to render.
#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <sstream>

#include "../command.hpp"
#include "sph/io/checkpoint_file.hpp"
#include "sph/io/text.hpp"
#include "sph/render/headless_display.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::read_file;
using sph::testing::Result;

std::size_t count_files(const fs::path& dir, const std::regex& pattern) {
    std::size_t n = 0;
    if (!fs::is_directory(dir)) return 0;
    for (const auto& entry : fs::directory_iterator(dir))
        n += std::regex_match(entry.path().filename().string(), pattern);
    return n;
}

// Whether process `pid` still runs (a zombie has ended: only its parent has not collected it).
bool running(long pid) {
    const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
    const auto state = stat.find(") ");
    return state != std::string::npos && stat[state + 2] != 'Z';
}

// The simulated times a .pvd collection lists, in order.
std::vector<double> pvd_times(const fs::path& file) {
    const std::string pvd = read_file(file);
    const std::regex dataset(R"rx(timestep="([^"]+)")rx");
    std::vector<double> times;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset); it != std::sregex_iterator(); ++it) {
        times.push_back(std::stod((*it)[1]));
    }
    return times;
}

class RenderCli : public sph::testing::CommandTest {};

TEST_F(RenderCli, TwoRanksWriteFramesSeriesAndPlot) {
    const fs::path out = dir_ / "block-drop";
    const Result result = run(sph::testing::under_mpirun(SPH_MPIEXEC, 2, SPH_VIS_EXECUTABLE),
                              {"--case", "block-drop", "--frame-every", "50", "--T", "0.05", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    // Steps 0, 50, ..., 500: eleven snapshots.
    EXPECT_EQ(count_files(out / "frames", std::regex(R"(frame_\d{6}\.png)")), 11u);
    EXPECT_TRUE(fs::exists(out / "frames" / "frame_000010.png"));
    EXPECT_EQ(count_files(out / "vtp", std::regex(R"(particles_\d{6}\.vtp)")), 11u);
    EXPECT_TRUE(fs::exists(out / "energy.png"));
    const std::vector<double> times = pvd_times(out / "particles.pvd");
    ASSERT_EQ(times.size(), 11u);
    for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GT(times[i], times[i - 1]);
    EXPECT_NEAR(times.back(), 0.05, 1e-12);
    // The command to assemble the frames is printed, and ffmpeg accepts the pattern as it is.
    EXPECT_NE(result.err.find("ffmpeg -framerate 30 -i '" + (out / "frames" / "frame_%06d.png").string() + "'"),
              std::string::npos)
        << result.err;
    if (!sph::render::find_program("ffmpeg").empty()) {
        const Result probe = run("ffmpeg", {"-v", "error", "-framerate", "30", "-i",
                                            (out / "frames" / "frame_%06d.png").string(), "-f", "null", "-"});
        EXPECT_EQ(probe.exit_code, 0) << probe.err;
    }
    // The run's own virtual X server, if it started one, is gone.
    const auto report = nlohmann::json::parse(read_file(out / "run.json"));
    const long server = report["rendering"]["xvfb_pid"].get<long>();
    if (report["rendering"]["mode"].get<std::string>().rfind("xvfb", 0) == 0) {
        ASSERT_GT(server, 0);
        EXPECT_FALSE(running(server)) << "the virtual X server " << server << " was left running";
    }
}

TEST_F(RenderCli, AdaptiveStepsGiveFramesAtTheRequestedTimes) {
    // k = 2e6: the stable step is a fraction of dt = 1e-4, so each output interval takes several
    // steps; frames still come every 10 intervals, at t = 0, 1e-3, ..., 1e-2 exactly.
    const fs::path out = dir_ / "stiff";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", "stiff/very-stiff-fluid", "--dt-mode", "adaptive", "--T",
                                                   "0.01", "--frame-every", "10", "--outputs", "energy", "vtp",
                                                   "frames", "--quiet", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(count_files(out / "frames", std::regex(R"(frame_\d{6}\.png)")), 11u);
    EXPECT_EQ(count_files(out / "vtp", std::regex(R"(particles_\d{6}\.vtp)")), 11u);
    const auto report = nlohmann::json::parse(read_file(out / "run.json"));
    EXPECT_GT(report["steps"].get<long>(), 100) << "the limits should have shortened the steps";
    const std::vector<double> times = pvd_times(out / "particles.pvd");
    ASSERT_EQ(times.size(), 11u);
    for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], 1e-3 * static_cast<double>(i), 1e-15);
}

TEST_F(RenderCli, TheFinalStateGetsAFrameWhenTIsNotAMultipleOfTheInterval) {
    // 125 steps with frames every 50: frames at steps 0, 50, 100 and, for the end, 125.
    const fs::path out = dir_ / "droplet";
    const Result result =
        run(SPH_VIS_EXECUTABLE, {"--case", "droplet", "--T", "0.0125", "--frame-every", "50", "--frame-size", "256x256",
                                 "--outputs", "vtp", "frames", "--quiet", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(count_files(out / "frames", std::regex(R"(frame_\d{6}\.png)")), 4u);
    EXPECT_TRUE(fs::exists(out / "frames" / "frame_000003.png"));
    const std::vector<double> times = pvd_times(out / "particles.pvd");
    ASSERT_EQ(times.size(), 4u);
    EXPECT_DOUBLE_EQ(times[2], 0.01);
    EXPECT_DOUBLE_EQ(times[3], 0.0125);
    // When T is a multiple, the last interval's frame is the final state's: no second one.
    const Result whole =
        run(SPH_VIS_EXECUTABLE, {"--case", "droplet", "--T", "0.01", "--frame-every", "50", "--frame-size", "256x256",
                                 "--outputs", "vtp", "--quiet", "--output", (dir_ / "whole").string()});
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    EXPECT_EQ(pvd_times(dir_ / "whole" / "particles.pvd").size(), 3u);
}

TEST_F(RenderCli, AFailedWriteOnRankZeroDoesNotLeaveTheOthersInAGather) {
    // energy.txt fails on rank 0 mid-run while snapshots keep gathering from every rank: the
    // ranks must still meet in the same collectives and stop together (a hang would hit timeout).
    fs::create_directories(dir_ / "out");
    fs::create_symlink("/dev/full", dir_ / "out" / "energy.txt");
    const Result result = run(
        "timeout 120 " + sph::testing::under_mpirun(SPH_MPIEXEC, 2, SPH_VIS_EXECUTABLE),
        {"--case", "block-drop", "--T", "0.3", "--frame-every", "7", "--quiet", "--output", (dir_ / "out").string()});
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_NE(result.err.find("sph-vis: rank 0 of 2: "), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("energy.txt: write failed"), std::string::npos) << result.err;
}

TEST_F(RenderCli, ThePrintedMovieCommandWorksForAnyPathAndFrameSize) {
    // A quote and a percent sign in the folder, an odd frame size: the command pasted as printed
    // makes the movie (ffmpeg reads % as its own; yuv420p needs even sizes).
    if (sph::render::find_program("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not installed";
    const fs::path out = dir_ / "it's 100%";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", "one-particle", "--T", "0.01", "--frame-every", "20",
                                                   "--frame-size", "201x151", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const auto line = result.err.find("frames: ffmpeg ");
    ASSERT_NE(line, std::string::npos) << result.err;
    const std::string command = result.err.substr(line + 8, result.err.find('\n', line) - line - 8);
    std::ofstream(dir_ / "movie.sh") << command << " -y -v error\n";
    const Result movie = run("sh", {(dir_ / "movie.sh").string()});
    EXPECT_EQ(movie.exit_code, 0) << command << "\n" << movie.err;
    EXPECT_GT(fs::file_size(out / "movie.mp4"), 1000u);
}

TEST_F(RenderCli, AKilledRunLeavesOnlyWholeFiles) {
    // Killed at once (SIGKILL, no chance to clean up) while frames and .vtp files are being
    // written: every file under its own name is whole, because each is written beside it and
    // renamed; energy.txt holds whole lines, flushed at least once a second; run.json is there
    // from the start and says the run did not end.
    const fs::path out = dir_ / "killed";
    const std::string command =
        std::string(SPH_VIS_EXECUTABLE) + " --case block-drop --frame-every 10 --frame-size 160x160 --quiet --output " +
        sph::shell_quoted(out.string()) + " 2>/dev/null & pid=$!; sleep 2.5; kill -KILL $pid; wait $pid";
    const Result killed = run("sh", {"-c", command});
    EXPECT_EQ(killed.exit_code, 128 + 9) << "the run should still have been going after 2.5 s";
    std::size_t vtp = 0, png = 0;
    for (const auto& entry : fs::directory_iterator(out / "vtp")) {
        if (entry.path().extension() != ".vtp") continue;
        vtkNew<vtkXMLPolyDataReader> reader;
        reader->SetFileName(entry.path().c_str());
        reader->Update();
        EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 651) << entry.path();
        ++vtp;
    }
    for (const auto& entry : fs::directory_iterator(out / "frames")) {
        if (entry.path().extension() != ".png") continue;
        vtkNew<vtkPNGReader> reader;
        reader->SetFileName(entry.path().c_str());
        reader->Update();
        int dims[3] = {0, 0, 0};
        reader->GetOutput()->GetDimensions(dims);
        EXPECT_EQ(dims[0], 160) << entry.path();
        ++png;
    }
    EXPECT_GT(vtp, 1u);
    EXPECT_GT(png, 1u);
    const auto report = nlohmann::json::parse(read_file(out / "run.json"));
    EXPECT_EQ(report["outcome"], "running");
    const std::string energy = read_file(out / "energy.txt");
    ASSERT_FALSE(energy.empty());
    EXPECT_EQ(energy.back(), '\n') << "a line cut short";
    std::istringstream lines(energy);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream fields(line);
        double t, kinetic, potential, total;
        EXPECT_TRUE(fields >> t >> kinetic >> potential >> total) << line;
    }
}

TEST_F(RenderCli, ARestartContinuesTheFramesSeriesAndPlotAsIfNeverStopped) {
    // Stopped at t = 0.123 (a checkpoint of its final state), continued to 0.3, against a run to
    // 0.3 in one go: every file the same bytes, numbering and .pvd entries included. Step 1230 is
    // not a multiple of the frame interval, so the first part also ends with a frame of its own
    // (frame 25), which the continued run replaces by that of step 1250, as the whole run has it.
    const std::vector<std::string> scene = {"--case", "block-drop", "--frame-every", "50", "--frame-size", "200x200",
                                            "--quiet"};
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
    EXPECT_EQ(files.size(), 6u + 2u * 61u);  // 61 frames and .vtp files at steps 0, 50, ..., 3000
    for (const fs::path& file : files) {
        if (file == "run.json" || file == ".sph-vis.lock") continue;
        EXPECT_TRUE(read_file(whole / file) == read_file(part / file)) << file << " differs";
    }
}

// Why `file`, left by a run, is not whole; empty when it is.
std::string not_whole(const fs::path& file) {
    const std::string bytes = read_file(file);
    const std::string name = file.filename().string();
    const auto ends_with = [&bytes](std::string_view end) {
        return bytes.size() >= end.size() && bytes.compare(bytes.size() - end.size(), end.size(), end) == 0;
    };
    if (name.ends_with(".partial")) return "a partial file left behind";
    if (name.ends_with(".png")) return ends_with(std::string_view("IEND\xae\x42\x60\x82", 8)) ? "" : "PNG without its end";
    if (name.ends_with(".vtp") || name.ends_with(".pvd")) return ends_with("</VTKFile>\n") ? "" : "VTK file cut short";
    if (name == "run.json") return nlohmann::json::accept(bytes) ? "" : "not JSON";
    if (name == "state.ckpt") {
        try {
            sph::decode_checkpoint(bytes);
            return "";
        } catch (const std::exception& error) {
            return error.what();
        }
    }
    if (name == "energy.txt" || name == "output.txt") {
        if (!bytes.empty() && bytes.back() != '\n') return "a line cut short";
        const std::size_t columns = name == "energy.txt" ? 4 : 2;
        std::istringstream lines(bytes);
        for (std::string line; std::getline(lines, line);) {
            std::istringstream fields(line);
            std::size_t count = 0;
            for (double value; fields >> value;) ++count;
            if (count != columns || !fields.eof()) return "a malformed line: " + line;
        }
        if (name == "output.txt" && std::count(bytes.begin(), bytes.end(), '\n') != 651) return "not every particle";
        return "";
    }
    if (name == ".sph-vis.lock") return "";
    return "an unexpected file";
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
        EXPECT_TRUE(read_file(whole / file) == read_file(part / file)) << file << " differs";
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

TEST_F(RenderCli, AnXvfbLostMidRunStopsTheRunLikeAFailedWrite) {
    const char* display = std::getenv("DISPLAY");
    if (display != nullptr && *display != '\0') GTEST_SKIP() << "frames go to the display " << display << ", not to an Xvfb";
    const fs::path out = dir_ / "lost";
    // The run's own Xvfb (its child) killed after the first checkpoint (step 1000, before frame
    // 60 at step 1200), while frames are being written: the run must stop
    // with one line and exit 1, not hang and not print Xlib's "X connection broken".
    const std::string start = std::string(SPH_VIS_EXECUTABLE) +
                              " --case block-drop --T 20 --frame-every 20 --frame-size 128x128 --quiet"
                              " --checkpoint-every 1000 --output " + sph::shell_quoted(out.string());
    const std::string frames = sph::shell_quoted((out / "frames" / "frame_000060.png").string());
    const Result result = run(
        "sh", {"-c", "timeout 120 " + start + " & run=$!; i=0; until [ -e " + frames + " ] || [ $i -ge 600 ]; do "
                     "sleep 0.05; i=$((i+1)); done; pkill -TERM -f 'Xvfb :' -P $(pgrep -P $run -d, || echo $run); "
                     "wait $run; echo exit=$? >&2"});
    EXPECT_NE(result.err.find("exit=1"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("went away during the run"), std::string::npos) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 2) << "one line and the exit code: " << result.err;
    for (const auto& entry : fs::recursive_directory_iterator(out)) {
        if (entry.is_regular_file()) {
            EXPECT_EQ(not_whole(entry.path()), "") << fs::relative(entry.path(), out);
        }
    }
    EXPECT_TRUE(fs::exists(out / "checkpoint" / "state.ckpt"));
    const auto report = nlohmann::json::parse(read_file(out / "run.json"));
    EXPECT_EQ(report["outcome"], "failed");
    EXPECT_NE(report["failure"].get<std::string>().find("went away during the run"), std::string::npos);
}

TEST_F(RenderCli, MovieIsMadeWithFfmpeg) {
    if (sph::render::find_program("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not installed";
    const fs::path out = dir_ / "droplet";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", "droplet", "--frame-every", "100", "--T", "0.1",
                                                   "--frame-size", "320x240", "--movie", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_GT(fs::file_size(out / "movie.mp4"), 1000u);
}

TEST_F(RenderCli, NoWayToRenderIsRefusedBeforeTheFirstStep) {
    if (sph::render::HeadlessDisplay::prepare(64, 64)->mode() == "osmesa") GTEST_SKIP() << "OSMesa needs no display";
    // No DISPLAY and no Xvfb on the PATH.
    const fs::path out = dir_ / "out";
    const Result result = run("env -u DISPLAY PATH=/nonexistent " SPH_VIS_EXECUTABLE,
                              {"--case", "dam-break", "--frame-every", "10", "--output", out.string()});
    EXPECT_EQ(result.exit_code, 3) << result.err;
    EXPECT_NE(result.err.find("xvfb"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("--frame-every 0"), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
