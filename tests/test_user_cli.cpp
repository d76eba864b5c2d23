// What a new user meets first: the progress on a terminal and off one, --version and -h, and an
// installed tree run from elsewhere.
#include <gtest/gtest.h>

#include <unistd.h>

#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.hpp"

namespace {

namespace fs = std::filesystem;

using sph::testing::read_file;
using sph::testing::Result;

class UserCli : public sph::testing::VisCommandTest {};

// Off a terminal (a batch job, mpirun, a file) progress is plain lines, one every --progress-every
// seconds, each a line of its own; --quiet has none.
TEST_F(UserCli, ProgressOffATerminalIsPlainLinesAndQuietHasNone) {
    const std::vector<std::string> scene = {"--case", "dam-break", "--T", "1", "--outputs", "energy", "--output",
                                            (dir_ / "out").string()};
    std::vector<std::string> args = scene;
    args.insert(args.end(), {"--progress-every", "0.02"});
    const Result result = run(args);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(result.err.find('\r'), std::string::npos);
    EXPECT_EQ(result.err.find('\033'), std::string::npos);
    std::istringstream lines(result.err);
    int progress_lines = 0;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("step ", 0) == 0) {
            ++progress_lines;
            EXPECT_TRUE(std::regex_search(line, std::regex(R"(^step \d+  t = \S+ of 1 s  dt = )"))) << line;
        }
    }
    EXPECT_GE(progress_lines, 1) << result.err;
    EXPECT_TRUE(result.err.ends_with("J/m\n")) << result.err;  // the summary, last
    args = scene;
    args.push_back("--quiet");
    const Result quiet = run(args);
    ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
    EXPECT_EQ(quiet.err, "");
}

// On a terminal the line is rewritten in place, cut to the terminal's width and cleared to its
// end, and whatever is written next starts a line of its own (script(1) gives the run a terminal).
TEST_F(UserCli, TheProgressLineFitsTheTerminalAndNeverSharesALine) {
    // With VTK, the frames' ffmpeg hint is written at the end, after the last progress line.
    const std::string frames = SPH_BUILT_WITH_VTK ? " --frame-every 2500 --frame-size 120x90" : " --outputs energy";
    const std::string command = "stty cols 50; " + sph::shell_quoted(SPH_VIS_EXECUTABLE) + " --case dam-break --T 2" +
                                frames + " --output " + sph::shell_quoted((dir_ / "out").string());
    const Result result = CommandTest::run("script -qefc " + sph::shell_quoted(command) + " /dev/null", {});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const std::string& shown = result.out;  // the terminal's bytes
    std::size_t progress_lines = 0;
    for (std::size_t at = shown.find("\rstep "); at != std::string::npos; at = shown.find("\rstep ", at + 1)) {
        const std::size_t end = shown.find("\033[K", at);
        ASSERT_NE(end, std::string::npos) << "not cleared to its end: " << shown.substr(at, 80);
        EXPECT_LE(end - at - 1, 49u) << shown.substr(at, end - at);
        EXPECT_EQ(shown.substr(at + 1, end - at - 1).find('\n'), std::string::npos);
        ++progress_lines;
    }
    EXPECT_GE(progress_lines, 1u) << shown;
    // The hint and the summary each start on a cleared line: never after the progress line's text.
    for (const char* message : {"frames: ffmpeg", "dam-break: 400 particles"}) {
        if (!SPH_BUILT_WITH_VTK && std::string(message) == "frames: ffmpeg") continue;
        const std::size_t at = shown.find(message);
        ASSERT_NE(at, std::string::npos) << shown;
        const bool starts_a_line = at == 0 || shown[at - 1] == '\n' || shown.compare(at - 4, 4, "\r\033[K") == 0;
        EXPECT_TRUE(starts_a_line) << message << " follows: " << shown.substr(at > 60 ? at - 60 : 0, 60);
    }
}

// --version says what was built from what, -h is --help, and neither needs a scene.
TEST_F(UserCli, VersionNamesTheCommitAndWhatTheBuildRunsWithAndDashHIsHelp) {
    const Result version = run({"--version"});
    ASSERT_EQ(version.exit_code, 0) << version.err;
    EXPECT_TRUE(version.err.empty()) << version.err;
    EXPECT_TRUE(std::regex_search(version.out, std::regex(R"(^sph-vis \d+\.\d+\.\d+ \(commit ([0-9a-f]{12}(\+changes)?|unknown), \w+ build\)\n)")))
        << version.out;
    EXPECT_NE(version.out.find(SPH_BUILT_WITH_VTK ? "VTK 9." : "no VTK"), std::string::npos) << version.out;
    EXPECT_NE(version.out.find(SPH_BUILT_WITH_MPI ? "(MPI " : "no MPI"), std::string::npos) << version.out;
    const Result help = run({"-h"});
    ASSERT_EQ(help.exit_code, 0) << help.err;
    EXPECT_EQ(help.out, run({"--help"}).out);
    EXPECT_EQ(help.out.rfind("Usage: sph-vis", 0), 0u) << help.out;
}

// run.json says what made the run: the program as --version names it, the command line, the host
// and the box.
TEST_F(UserCli, RunJsonNamesTheProgramTheCommandLineTheHostAndTheBox) {
    const std::vector<std::string> args = {"--case", "four-particles", "--T", "0.01", "--quiet", "--outputs", "energy",
                                           "--output", (dir_ / "out").string()};
    ASSERT_EQ(run(args).exit_code, 0);
    const auto report = nlohmann::json::parse(read_file(dir_ / "out" / "run.json"));
    const std::string version = run({"--version"}).out;
    const auto& program = report["program"];
    EXPECT_EQ(version.substr(0, version.find('\n')), "sph-vis " + program["version"].get<std::string>() + " (commit " +
                                                         program["commit"].get<std::string>() + ", " +
                                                         program["build_type"].get<std::string>() + " build)");
    EXPECT_NE(version.find(program["rendering"].get<std::string>()), std::string::npos) << version;
    EXPECT_NE(version.find(program["mpi"].get<std::string>()), std::string::npos) << version;
    EXPECT_EQ(report["command_line"].get<std::vector<std::string>>(), args);
    char host[256] = "";
    ASSERT_EQ(gethostname(host, sizeof host - 1), 0);
    EXPECT_EQ(report["host"].get<std::string>(), host);
    EXPECT_EQ(report["box"], nlohmann::json({{"x0", 0.0}, {"x1", 1.0}, {"y0", 0.0}, {"y1", 1.0}}));
}

// An installed tree, moved to another prefix and run from another folder: sph-vis finds the cases
// installed beside it, not the source tree's, and sph-study comes with the data it reads.
TEST_F(UserCli, AnInstalledTreeFindsItsOwnCasesWhereverItIsAndRunsFromAnyFolder) {
    const fs::path prefix = dir_ / "prefix", moved = dir_ / "moved", elsewhere = dir_ / "elsewhere";
    const Result installed = CommandTest::run(SPH_CMAKE_COMMAND, {"--install", SPH_BUILD_DIR, "--prefix", prefix.string()});
    ASSERT_EQ(installed.exit_code, 0) << installed.err;
    fs::rename(prefix, moved);
    fs::create_directories(elsewhere);
    const std::string from_elsewhere = "cd " + sph::shell_quoted(elsewhere.string()) + " && ";
    const Result result = CommandTest::run(from_elsewhere + sph::shell_quoted((moved / "bin" / "sph-vis").string()),
                                           {"--case", "four-particles", "--T", "0.01", "--quiet", "--outputs", "energy"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(elsewhere / "output" / "four-particles" / "run.json"));
    EXPECT_EQ(fs::path(report["case_file"].get<std::string>()), moved / "share" / "sph-vis" / "cases" / "four-particles.ini");
    const Result unknown = CommandTest::run(from_elsewhere + sph::shell_quoted((moved / "bin" / "sph-vis").string()),
                                            {"--case", "nowhere"});
    EXPECT_EQ(unknown.exit_code, 2);
    EXPECT_NE(unknown.err.find((moved / "share" / "sph-vis" / "cases").string()), std::string::npos) << unknown.err;
    if (SPH_BUILT_WITH_VTK) {
        EXPECT_TRUE(fs::is_regular_file(moved / "share" / "sph-vis" / "data" / "martin_moyce_1952_surge_front.csv"));
        EXPECT_EQ(CommandTest::run(from_elsewhere + sph::shell_quoted((moved / "bin" / "sph-study").string()), {"--help"})
                      .exit_code,
                  0);
    }
}

}  // namespace
