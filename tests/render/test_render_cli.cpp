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

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "../command.hpp"
#include "run_files.hpp"
#include "sph/io/text.hpp"
#include "sph/render/headless_display.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::read_file;
using sph::testing::Result;
using sph::testing::count_files;
using sph::testing::running;

// The simulated times a .pvd collection lists, in order.
std::vector<double> pvd_times(const fs::path& file) {
    const std::string pvd = read_file(file);
    const std::regex dataset(R"rx(timestep="([^"]+)" group="" part="0")rx");
    std::vector<double> times;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset); it != std::sregex_iterator(); ++it) {
        times.push_back(std::stod((*it)[1]));
    }
    return times;
}

using sph::testing::RenderCli;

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
    // The walls are the series' part 1 at every time: the band from the box's sides to h/2 inside.
    const std::string pvd = read_file(out / "particles.pvd");
    const std::regex wall_entry(R"(part="1" file="box.vtp")");
    EXPECT_EQ(sph::testing::count_matches(pvd, wall_entry), 11);
    vtkNew<vtkXMLPolyDataReader> walls;
    walls->SetFileName((out / "box.vtp").c_str());
    walls->Update();
    ASSERT_EQ(walls->GetOutput()->GetNumberOfPolys(), 4);
    double bounds[6];
    walls->GetOutput()->GetBounds(bounds);
    EXPECT_DOUBLE_EQ(bounds[0], 0.0);
    EXPECT_DOUBLE_EQ(bounds[1], 1.0);
    double inner[3];
    walls->GetOutput()->GetPoint(4, inner);  // the inner ring's lower left corner
    EXPECT_NEAR(inner[0], 0.005, 1e-7);      // h / 2 (float points)
    EXPECT_NEAR(inner[1], 0.005, 1e-7);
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

TEST_F(RenderCli, ParticlesBeyondTheColourRangeAreCountedAsTheVtpFilesHoldThem) {
    // The block drop's splash with a range that ends at 2 m/s: run.json's counts against the
    // speeds of the same snapshots in the .vtp files.
    const fs::path out = dir_ / "range";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", "block-drop", "--T", "0.5", "--frame-every", "250",
                                                   "--frame-size", "160", "--color-range", "0", "2", "--output",
                                                   out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    long frames_beyond = 0, most_above = 0;
    double fastest = 0;
    for (const auto& entry : fs::directory_iterator(out / "vtp")) {
        vtkNew<vtkXMLPolyDataReader> reader;
        reader->SetFileName(entry.path().c_str());
        reader->Update();
        vtkDataArray* speed = reader->GetOutput()->GetPointData()->GetArray("speed");
        ASSERT_NE(speed, nullptr) << entry.path();
        long above = 0;
        for (vtkIdType i = 0; i < speed->GetNumberOfTuples(); ++i) {
            above += speed->GetTuple1(i) > 2.0;
            fastest = std::max(fastest, speed->GetTuple1(i));
        }
        frames_beyond += above > 0;
        most_above = std::max(most_above, above);
    }
    ASSERT_GT(frames_beyond, 0) << "the splash is faster than 2 m/s";
    const auto rendering = nlohmann::json::parse(read_file(out / "run.json"))["rendering"];
    EXPECT_EQ(rendering["frames_out_of_colour_range"].get<long>(), frames_beyond);
    EXPECT_EQ(rendering["most_particles_above_colour_range"].get<long>(), most_above);
    EXPECT_EQ(rendering["most_particles_below_colour_range"].get<long>(), 0);
    EXPECT_EQ(rendering["highest_colour_value"].get<double>(), fastest);
    EXPECT_EQ(rendering["colour_range_high"].get<double>(), 2.0);
    // The user is told, with a range that covers the run.
    EXPECT_NE(result.err.find("beyond the colour range [0, 2] m/s"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("--color-range 0 "), std::string::npos) << result.err;

    const fs::path wide = dir_ / "wide";
    const Result covered = run(SPH_VIS_EXECUTABLE, {"--case", "block-drop", "--T", "0.5", "--frame-every", "250",
                                                    "--frame-size", "160", "--color-range", "0", "100", "--output",
                                                    wide.string()});
    ASSERT_EQ(covered.exit_code, 0) << covered.err;
    EXPECT_EQ(nlohmann::json::parse(read_file(wide / "run.json"))["rendering"]["frames_out_of_colour_range"], 0);
    EXPECT_EQ(covered.err.find("beyond the colour range"), std::string::npos) << covered.err;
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
    // from the start and says the run did not end. Nor can its private X server's cookie be left
    // behind: the server reads it from a file in memory (-auth /dev/fd/N), never from a path.
    const fs::path out = dir_ / "killed";
    // Killed once 50 frames and the first flush of energy.txt are out, with some 20,000 frames to
    // go: in the middle of writing them.
    const std::string frames = sph::shell_quoted((out / "frames" / "frame_000050.png").string());
    const std::string energy_file = sph::shell_quoted((out / "energy.txt").string());
    const std::string command =
        std::string(SPH_VIS_EXECUTABLE) + " --case block-drop --T 20 --frame-every 10 --frame-size 160x160 --quiet " +
        "--output " + sph::shell_quoted(out.string()) + " 2>/dev/null & pid=$!; i=0; until [ -e " + frames + " ] && [ -s " +
        energy_file + " ] || [ $i -ge 1200 ]; do sleep 0.05; i=$((i+1)); done; sleep 0.2; "
        "for server in $(pgrep -P $pid Xvfb); do tr '\\0' ' ' < /proc/$server/cmdline; echo; done; "
        "kill -KILL $pid; wait $pid";
    const Result killed = run("sh", {"-c", command});
    EXPECT_EQ(killed.exit_code, 128 + 9) << "the run should still have been going";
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
    // The run's own Xvfb, when it had one (not when frames went to a display of the machine).
    if (killed.out.find("Xvfb") != std::string::npos) {
        EXPECT_NE(killed.out.find(" -auth /dev/fd/"), std::string::npos) << killed.out;
    }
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

TEST_F(RenderCli, MovieIsMadeWithFfmpeg) {
    if (sph::render::find_program("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not installed";
    const fs::path out = dir_ / "droplet";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", "droplet", "--frame-every", "100", "--T", "0.1",
                                                   "--frame-size", "320x240", "--movie", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_GT(fs::file_size(out / "movie.mp4"), 1000u);
}

TEST_F(RenderCli, WithoutPngFramesTheMovieIsStreamedIntoFfmpegAsTheRunGoes) {
    if (sph::render::find_program("ffprobe").empty()) GTEST_SKIP() << "ffmpeg is not installed";
    // Odd sizes are padded to even ones, as for the movie made of PNG files.
    const fs::path out = dir_ / "streamed";
    const std::vector<std::string> scene = {"--case", "block-drop", "--frame-every", "20", "--frame-size", "127x95",
                                            "--outputs", "energy", "vtp", "--movie", "--quiet"};
    std::vector<std::string> args = scene;
    args.insert(args.end(), {"--T", "0.1", "--output", out.string()});
    const Result result = run(SPH_VIS_EXECUTABLE, args);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_FALSE(fs::exists(out / "frames")) << "no PNG frames were asked for";
    EXPECT_FALSE(fs::exists(out / "movie.mp4.partial"));
    // Steps 0, 20, ..., 1000: 51 frames, in the .vtp series too.
    const Result probe = run("ffprobe", {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                         "stream=nb_read_frames,width,height", "-of", "csv=p=0",
                                         (out / "movie.mp4").string()});
    EXPECT_EQ(probe.out, "128,96,51\n") << probe.err;
    EXPECT_EQ(pvd_times(out / "particles.pvd").size(), 51u);
    // Stopped by a signal, it leaves no movie; a restart could not continue one, and is refused.
    const fs::path stopped = dir_ / "stopped";
    std::string command = SPH_VIS_EXECUTABLE;
    for (const std::string& word : scene) {
        command += ' ';
        command += word;
    }
    command += " --T 50 --output " + sph::shell_quoted(stopped.string());
    const Result interrupted = run("sh", {"-c", sph::testing::sigterm_once_written(command, stopped / "energy.txt")});
    EXPECT_NE(interrupted.err.find("exit=5"), std::string::npos) << interrupted.err;
    EXPECT_FALSE(fs::exists(stopped / "movie.mp4"));
    EXPECT_FALSE(fs::exists(stopped / "movie.mp4.partial"));
    args = scene;
    args.insert(args.end(), {"--T", "60", "--restart", stopped.string()});
    const Result restart = run(SPH_VIS_EXECUTABLE, args);
    EXPECT_EQ(restart.exit_code, 2) << restart.err;
    EXPECT_NE(restart.err.find("--restart cannot continue"), std::string::npos) << restart.err;
}

TEST_F(RenderCli, FramesAreTheSameBytesWithAnyNumberOfEncodersAndThePlotNeedsNoDisplay) {
    // Encoders finish frames in any order: the files must not depend on how many there are.
    const std::vector<std::string> scene = {"--case", "block-drop", "--T", "0.1", "--frame-every", "20",
                                            "--frame-size", "200x150", "--quiet"};
    std::vector<fs::path> outs;
    for (const char* encoders : {"1", "3"}) {
        outs.push_back(dir_ / (std::string("encoders-") + encoders));
        std::vector<std::string> args = scene;
        args.insert(args.end(), {"--encoders", encoders, "--output", outs.back().string()});
        const Result result = run(SPH_VIS_EXECUTABLE, args);
        ASSERT_EQ(result.exit_code, 0) << result.err;
        const auto report = nlohmann::json::parse(read_file(outs.back() / "run.json"));
        EXPECT_EQ(report["rendering"]["encoder_threads"].get<double>(), std::stod(encoders));
    }
    ASSERT_EQ(count_files(outs[0] / "frames", std::regex(R"(frame_\d{6}\.png)")), 51u);
    for (const auto& entry : fs::recursive_directory_iterator(outs[0])) {
        const fs::path file = fs::relative(entry.path(), outs[0]);
        if (!entry.is_regular_file() || file == "run.json" || file == ".sph-vis.lock") continue;
        EXPECT_EQ(sph::testing::difference(outs[0], outs[1], file), "");
    }
    // Without frames, energy.png is drawn with no display at all: no DISPLAY and no Xvfb on the PATH.
    const fs::path plot = dir_ / "plot";
    const Result result = run("env -u DISPLAY PATH=/nonexistent " SPH_VIS_EXECUTABLE,
                              {"--case", "block-drop", "--T", "0.1", "--frame-size", "200x150", "--quiet", "--output",
                               plot.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_TRUE(fs::exists(plot / "energy.png"));
    EXPECT_TRUE(read_file(plot / "energy.png") == read_file(outs[0] / "energy.png")) << "the same plot either way";
}

TEST_F(RenderCli, TheSolverGivesTheOutputACoreOfItsOwnOnceFramesFallBehind) {
    // A run with no snapshots shows the default; a frame at every step cannot keep up with 10,000
    // particles (enough for two threads' shares), so that run ends one thread short of it, with
    // the same files as one that had that many from the start.
    const std::vector<std::string> scene = {"--case", "dam-break", "--h",           "0.002",   "--dt",   "2e-5",
                                            "--T",    "0.002",     "--frame-size", "200x150", "--quiet"};
    const auto threads_of = [&](const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args = scene;
        extra.insert(extra.end(), {"--output", (dir_ / name).string()});
        args.insert(args.end(), extra.begin(), extra.end());
        const Result result = run(SPH_VIS_EXECUTABLE, args);
        EXPECT_EQ(result.exit_code, 0) << result.err;
        return nlohmann::json::parse(read_file(dir_ / name / "run.json"))["threads_per_rank"].get<int>();
    };
    const int cores = threads_of("default", {"--frame-every", "0"});
    if (cores < 2) GTEST_SKIP() << "one core: no thread to give";
    EXPECT_EQ(threads_of("behind", {"--frame-every", "1"}), cores - 1);
    threads_of("fewer", {"--frame-every", "1", "--threads", std::to_string(cores - 1)});
    for (const char* file : {"energy.txt", "output.txt", "frames/frame_000100.png", "vtp/particles_000100.vtp"}) {
        EXPECT_EQ(sph::testing::difference(dir_ / "behind", dir_ / "fewer", file), "");
    }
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
