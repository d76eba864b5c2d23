// What a new user meets first: the progress on a terminal and off one, --version and -h, and an
// installed tree run from elsewhere.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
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

// The Debian package: made by cpack from this build, it declares what it needs (each a package
// of this machine's Debian) and, unpacked into a folder of its own, runs and finds its cases.
TEST_F(UserCli, TheDebianPackageDeclaresItsDependenciesAndRunsUnpacked) {
    const fs::path cpack = fs::path(SPH_CMAKE_COMMAND).parent_path() / "cpack";
    if (!fs::exists(cpack) || !fs::exists("/usr/bin/dpkg-deb")) GTEST_SKIP() << "no cpack or dpkg-deb here";
    const fs::path packages = dir_ / "packages", root = dir_ / "root";
    const Result packed = CommandTest::run(cpack.string(), {"--config", (fs::path(SPH_BUILD_DIR) / "CPackConfig.cmake").string(),
                                                            "-G", "DEB", "-B", packages.string()});
    ASSERT_EQ(packed.exit_code, 0) << packed.out << packed.err;
    fs::path deb;
    for (const auto& entry : fs::directory_iterator(packages)) {
        if (entry.path().extension() == ".deb") deb = entry.path();
    }
    ASSERT_FALSE(deb.empty()) << packed.out;
    const Result fields = CommandTest::run("dpkg-deb", {"-f", deb.string(), "Depends"});
    ASSERT_EQ(fields.exit_code, 0) << fields.err;
    const std::string depends = fields.out;
    std::vector<std::string> needed = {"libc6", "libstdc++6"};
    if (SPH_BUILT_WITH_MPI) needed.insert(needed.end(), {"openmpi-bin", "libopenmpi3"});
    if (SPH_BUILT_WITH_VTK) needed.insert(needed.end(), {"libvtk9", "xvfb", "fonts-dejavu-core"});
    for (const std::string& package : needed) {
        EXPECT_NE(depends.find(package), std::string::npos) << package << " missing from: " << depends;
    }
    if (!SPH_BUILT_WITH_VTK) {
        EXPECT_EQ(depends.find("xvfb"), std::string::npos) << "a build without frames needs no X";
    }
    // Every package named is one this Debian has installed (the tests' machine runs sph-vis).
    std::istringstream list(depends);
    for (std::string item; std::getline(list, item, ',');) {
        std::istringstream words(item);
        std::string name;
        words >> name;
        const Result known = CommandTest::run("dpkg-query", {"-W", "-f", "${Status}", name});
        EXPECT_NE(known.out.find("install ok installed"), std::string::npos) << name << ": " << known.out << known.err;
    }
    ASSERT_EQ(CommandTest::run("dpkg-deb", {"-x", deb.string(), root.string()}).exit_code, 0);
    const fs::path elsewhere = dir_ / "elsewhere";
    fs::create_directories(elsewhere);
    const Result result =
        CommandTest::run("cd " + sph::shell_quoted(elsewhere.string()) + " && " +
                             sph::shell_quoted((root / "usr" / "bin" / "sph-vis").string()),
                         {"--case", "four-particles", "--T", "0.01", "--quiet", "--outputs", "energy"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const auto report = nlohmann::json::parse(read_file(elsewhere / "output" / "four-particles" / "run.json"));
    EXPECT_EQ(fs::path(report["case_file"].get<std::string>()),
              root / "usr" / "share" / "sph-vis" / "cases" / "four-particles.ini");
    const std::string copyright = read_file(root / "usr" / "share" / "doc" / "sph-vis" / "copyright");
    EXPECT_EQ(copyright.rfind("Copyright (c) 2026, the sph-vis authors\n", 0), 0u) << copyright.substr(0, 200);
    EXPECT_NE(copyright.find("Redistribution and use in source and binary forms"), std::string::npos);
}

// diagnostics.csv: a header, then a row per output time with the step that led to it, read
// against energy.txt (the same times), the acoustic limit's formula (h / (sqrt(k h / 2), the
// model's wave speed, + the largest speed at the start of the step, the row before's)) and
// run.json (the maxima over the run).
TEST_F(UserCli, DiagnosticsFollowTheStepsAndAgreeWithEnergyTxtAndRunJson) {
    const fs::path out = dir_ / "diagnostics";
    const Result result = run({"--case", "dam-break", "--T", "0.05", "--outputs", "energy", "diagnostics", "--output",
                               out.string(), "--quiet"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    std::istringstream table(read_file(out / "diagnostics.csv"));
    std::string header;
    std::getline(table, header);
    EXPECT_EQ(header,
              "t,dt,dt_limit_acoustic,dt_limit_viscous,dt_limit_force,max_density_deviation,max_speed,wall_energy_removed");
    std::vector<std::array<double, 8>> rows;
    for (std::string line; std::getline(table, line);) {
        std::array<double, 8> row{};
        std::istringstream fields(line);
        std::string field;
        for (double& value : row) {
            ASSERT_TRUE(std::getline(fields, field, ',')) << line;
            value = std::stod(field);
        }
        rows.push_back(row);
    }
    std::istringstream energies(read_file(out / "energy.txt"));
    std::vector<double> times;
    for (std::string line; std::getline(energies, line);) times.push_back(std::stod(line));
    ASSERT_EQ(rows.size(), 500u);
    ASSERT_EQ(times.size(), rows.size() + 1);  // energy.txt has t = 0 too
    const double h = 0.01, sound = std::sqrt(2000.0 * h / 2);
    double fastest = 0, most_compressed = 0;
    for (std::size_t n = 0; n < rows.size(); ++n) {
        EXPECT_EQ(rows[n][0], times[n + 1]) << "row " << n;
        EXPECT_EQ(rows[n][1], 1e-4);
        EXPECT_EQ(rows[n][3], 1000 * h * h / 1.0);  // rho0 h^2 / mu
        if (n > 0) {
            EXPECT_DOUBLE_EQ(rows[n][2], h / (sound + rows[n - 1][6])) << "row " << n;
            EXPECT_GE(rows[n][7], rows[n - 1][7]) << "the walls' energy only grows";
        }
        fastest = std::max(fastest, rows[n][6]);
        most_compressed = std::max(most_compressed, rows[n][5]);
    }
    const auto proxies = nlohmann::json::parse(read_file(out / "run.json"))["error_proxies"];
    EXPECT_EQ(fastest, proxies["max_speed"].get<double>());
    EXPECT_EQ(most_compressed, proxies["max_density_deviation"].get<double>());
    EXPECT_EQ(rows.back()[7], proxies["wall_energy_removed"].get<double>());
    EXPECT_GT(rows.back()[7], 0.0) << "the dam break reaches the wall by t = 0.05 s";
}

}  // namespace
