// sph-vis run as a user runs it: bad input gives one line and exit code 2 and writes nothing;
// every scene writes well-formed files; the same run twice writes the same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.hpp"

namespace {

namespace fs = std::filesystem;

using sph::testing::read_file;
using sph::testing::Result;

class Cli : public sph::testing::VisCommandTest {};

TEST_F(Cli, BadInputGivesOneLineExitCode2AndNoOutput) {
    const fs::path bad_file = dir_ / "bad.ini";
    std::ofstream(bad_file) << "k = 2000\ncolour = blue\npoint = 0.5 0.5\n";
    const fs::path malformed = dir_ / "malformed.ini";
    std::ofstream(malformed) << "point = 0.5 0.5\nmu = lots\n";
    const std::vector<std::vector<std::string>> bad = {
        {"--case", "dam-break", "--frobnicate"},
        {"--case", "dam-break", "--h", "0"},
        {"--case", "dam-break", "--h", "-1"},
        {"--case", "dam-break", "--dt", "0"},
        {"--case", "dam-break", "--dt", "-1"},
        {"--case", "dam-break", "--T", "-0.5"},
        {"--case", "dam-break", "--e", "2"},
        {"--case", "dam-break", "--e", "-1"},
        {"--case", "dam-break", "--g", "nan"},
        {"--case", "dam-break", "--k", "twelve"},
        {"--case", "dam-break", "--velocity", "1e200", "0"},  // finite, but its energy is not
        {"--case", "dam-break", "--T", "0.01", "0.5"},        // a word that is no option's
        {"--case", "dam-break", "--spacing", "0.0002"},       // 2518 particles in one cell of h
        {"--case", "dam-break", "--T", "1e7"},                // 1e11 lines of energy.txt: 7.4 TB
        {"--case", "dam-break", "--encoders", "0"},
        {"--case", "dam-break", "--encoders", "two"},
        {"--case", "dam-break", "--progress-every", "0"},
        {"--case", "dam-break", "--progress-every", "soon"},
        {"--case", "nowhere"},
        {"--case", bad_file.string()},
        {"--case", malformed.string()},
        {},
    };
    for (auto args : bad) {
        const fs::path out = dir_ / "out";
        args.insert(args.end(), {"--output", out.string()});
        const Result result = run(args);
        EXPECT_EQ(result.exit_code, 2) << result.err;
        ASSERT_FALSE(result.err.empty());
        EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << "more than one line: " << result.err;
        EXPECT_EQ(result.err.rfind("sph-vis: ", 0), 0u) << result.err;
        EXPECT_FALSE(fs::exists(out)) << "output written despite: " << result.err;
        EXPECT_TRUE(result.out.empty());
    }
    EXPECT_NE(run({"--case", bad_file.string()}).err.find("bad.ini:2: unknown key 'colour'"), std::string::npos);
    EXPECT_NE(run({"--case", malformed.string()}).err.find("malformed.ini:2"), std::string::npos);
    EXPECT_NE(run({"--case", "dam-break", "--spacing", "0.0002"}).err.find("puts 2518 particles in one cell"),
              std::string::npos);
    EXPECT_NE(run({"--case", "dam-break", "--T", "1e7"}).err.find("the run would write about 7.4 TB"), std::string::npos);
}

TEST_F(Cli, ARunOfADayOrMoreSaysSoAtOnce) {
    // 2e8 output times of a dam break: a note before the first step. At about 2e4 steps a
    // second, T = 2e6 s would take some ten days: a note after two seconds.
    const fs::path out = dir_ / "long";
    const std::string start = std::string(SPH_VIS_EXECUTABLE) + " --case dam-break --T 20000 --quiet --outputs "
                              "positions --output " + sph::shell_quoted(out.string());
    Result result = run("sh", {"-c", start + " & run=$!; sleep 0.5; kill -TERM $run; wait $run"});
    EXPECT_EQ(result.err.rfind("sph-vis: note: a long run: 200000000 output times of 400 particles", 0), 0u)
        << result.err;
    const std::string longer = std::string(SPH_VIS_EXECUTABLE) + " --case dam-break --T 2000000 --quiet --outputs "
                               "positions --output " + sph::shell_quoted(out.string());
    result = run("sh", {"-c", longer + " & run=$!; sleep 3.5; kill -TERM $run; wait $run"});
    EXPECT_NE(result.err.find("sph-vis: note: at its speed so far"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("more days"), std::string::npos) << result.err;
}

TEST_F(Cli, HelpPrintsTheOptions) {
    const Result result = run({"--help"});
    EXPECT_EQ(result.exit_code, 0);
    for (const char* option : {"--case", "--output", "--quiet", "--dt", "--T", "--ic-dam-break", "--walls"}) {
        EXPECT_NE(result.out.find(option), std::string::npos) << option;
    }
}

std::vector<std::vector<double>> numeric_rows(const std::string& text, std::size_t columns) {
    std::vector<std::vector<double>> rows;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream fields(line);
        std::vector<double> row;
        for (std::string field; fields >> field;) {
            std::size_t used = 0;
            row.push_back(std::stod(field, &used));
            EXPECT_EQ(used, field.size()) << line;
        }
        EXPECT_EQ(row.size(), columns) << line;
        EXPECT_EQ(line.find("  "), std::string::npos) << "fields are separated by one space: " << line;
        rows.push_back(row);
    }
    return rows;
}

TEST_F(Cli, EveryScenesWritesWellFormedFiles) {
    const std::map<std::string, std::size_t> scenes = {
        {"one-particle", 1}, {"two-particles", 2}, {"three-particles", 3}, {"four-particles", 4},
        {"dam-break", 400},  {"block-drop", 651},  {"droplet", 317},
    };
    for (const auto& [name, count] : scenes) {
        const fs::path out = dir_ / name;
        const Result result = run({"--case", name, "--T", "0.02", "--output", out.string()});
        ASSERT_EQ(result.exit_code, 0) << result.err;
        EXPECT_NE(result.err.find(name + ": " + std::to_string(count) + " particles, 200 steps"), std::string::npos)
            << result.err;

        const auto energy = numeric_rows(read_file(out / "energy.txt"), 4);
        ASSERT_EQ(energy.size(), 201u) << name;
        for (std::size_t n = 0; n < energy.size(); ++n) {
            EXPECT_NEAR(energy[n][0], 1e-4 * static_cast<double>(n), 1e-15) << name;
            for (const double v : energy[n]) EXPECT_TRUE(std::isfinite(v)) << name;
            if (n > 0) {
                EXPECT_GT(energy[n][1], 0.0) << name << ": everything falls from rest";
            }
            EXPECT_NEAR(energy[n][3], energy[n][1] + energy[n][2], 1e-14 * std::abs(energy[n][3])) << name;
        }
        EXPECT_EQ(energy[0][1], 0.0) << "the initial state is at rest";

        const auto positions = numeric_rows(read_file(out / "output.txt"), 2);
        ASSERT_EQ(positions.size(), count) << name;
        for (const auto& p : positions) {
            EXPECT_GE(p[0], 0.01);
            EXPECT_LE(p[0], 0.99);
            EXPECT_GE(p[1], 0.01);
            EXPECT_LE(p[1], 0.99);
        }

        const auto report = nlohmann::json::parse(read_file(out / "run.json"));
        // The files agree with each other: E_p of the last line is m g sum y of output.txt.
        double height = 0.0;
        for (const auto& p : positions) height += p[1];
        const double mass = report["mass"], g = report["parameters"]["g"];
        EXPECT_NEAR(energy.back()[2], mass * g * height, 1e-12 * energy.back()[2]) << name;
        EXPECT_EQ(report["scene"], name);
        EXPECT_EQ(report["particles"], count);
        EXPECT_EQ(report["steps"], 200);
        EXPECT_EQ(report["ranks"], 1);
        EXPECT_EQ(report["parameters"]["dt"], 1e-4);
        EXPECT_GT(report["wall_time_s"].get<double>(), 0.0);
        EXPECT_GT(report["particle_steps_per_second"].get<double>(), 0.0);
        for (const char* stage :
             {"bin", "density", "pressure", "forces", "integrate", "walls", "energies", "observe"}) {
            EXPECT_TRUE(report["stage_seconds"].contains(stage)) << stage;
        }
    }
}

TEST_F(Cli, TheSameRunTwiceWritesTheSameBytes) {
    for (const char* name : {"block-drop", "four-particles"}) {
        const Result first = run({"--case", name, "--T", "0.05", "--output", (dir_ / "a").string(), "--quiet"});
        const Result second = run({"--case", name, "--T", "0.05", "--output", (dir_ / "b").string(), "--quiet"});
        ASSERT_EQ(first.exit_code, 0);
        ASSERT_EQ(second.exit_code, 0);
        EXPECT_TRUE(first.err.empty()) << "--quiet prints nothing: " << first.err;
        for (const char* file : {"energy.txt", "output.txt"}) {
            const std::string a = read_file(dir_ / "a" / file);
            EXPECT_GE(std::count(a.begin(), a.end(), '\n'), 4) << name << " " << file << ": a line per particle or step";
            EXPECT_EQ(a, read_file(dir_ / "b" / file)) << name << " " << file;
        }
    }
}

TEST_F(Cli, OutputsTheSceneDoesNotAskForAreNotWritten) {
    const fs::path scene = dir_ / "quiet.ini";
    std::ofstream(scene) << "point = 0.5 0.5\nT = 0.01\noutputs = energy\n";
    const Result result = run({"--case", scene.string(), "--output", (dir_ / "o").string(), "--quiet"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_TRUE(fs::exists(dir_ / "o" / "energy.txt"));
    EXPECT_FALSE(fs::exists(dir_ / "o" / "output.txt"));
}

TEST_F(Cli, FramesInABuildWithoutVtkAreRefusedAtStartUp) {
    if (SPH_BUILT_WITH_VTK) GTEST_SKIP() << "this build has VTK: the render tests cover frames";
    const fs::path out = dir_ / "out";
    const Result result = run({"--case", "block-drop", "--frame-every", "50", "--output", out.string()});
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_NE(result.err.find("need a build with VTK"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("--frame-every 0"), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    EXPECT_FALSE(fs::exists(out));
    // Without frames, the same build runs, and skips the energy plot with a word.
    const Result plain = run({"--case", "one-particle", "--T", "0.01", "--output", out.string()});
    EXPECT_EQ(plain.exit_code, 0) << plain.err;
    EXPECT_NE(plain.err.find("energy.png skipped"), std::string::npos) << plain.err;
}
TEST_F(Cli, FluidsRestingOnTheFloorCompleteWithoutABlowUp) {
    // Nothing to fall: the energy check still has a scale (a fall of every particle by h).
    for (const std::vector<std::string>& scene :
         {std::vector<std::string>{"--case", "one-particle", "--point", "0.5", "h"},
          {"--case", "dam-break", "--block", "0", "1", "0", "0.01"}}) {
        std::vector<std::string> args = scene;
        args.insert(args.end(), {"--T", "1", "--quiet", "--outputs", "energy", "--output", (dir_ / "out").string()});
        const Result result = run(args);
        EXPECT_EQ(result.exit_code, 0) << result.err;
        const auto report = nlohmann::json::parse(read_file(dir_ / "out" / "run.json"));
        EXPECT_EQ(report["outcome"], "completed");
        EXPECT_GT(report["energy_check"]["energy_scale"].get<double>(), 0.0);
    }
}

TEST_F(Cli, TwoParticlesInABoxOf1e10CellsFallToTheFloor) {
    // h = 1e-5 in a unit box: 1e10 cells of h, which a dense grid could not hold. Far apart, the
    // two particles never pair: each falls on its own to the floor clamp, h above the floor.
    const fs::path far_apart = dir_ / "far.ini";
    std::ofstream(far_apart) << "point = 0.001 0.001\npoint = 0.999 0.999\nh = 1e-5\n";
    const fs::path out = dir_ / "out";
    const Result result = run({"--case", far_apart.string(), "--quiet", "--outputs", "positions", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    std::istringstream positions(read_file(out / "output.txt"));
    for (const double x0 : {0.001, 0.999}) {
        double x = 0, y = 0;
        ASSERT_TRUE(positions >> x >> y);
        EXPECT_DOUBLE_EQ(x, x0);
        EXPECT_DOUBLE_EQ(y, 1e-5);
    }
}

TEST_F(Cli, NamesStayInsideTheOutputFolderAndAnyEncodingGivesValidJson) {
    for (const char* name : {"../../escaped", "/absolute", "a/b", "..", "tab\there"}) {
        const Result result = run({"--case", "one-particle", "--T", "0.001", "--name", name, "--quiet"});
        EXPECT_EQ(result.exit_code, 2) << name << ": " << result.err;
        EXPECT_NE(result.err.find("key 'name'"), std::string::npos) << result.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / ".." / "escaped"));
    const Result latin1 = run({"--case", "one-particle", "--T", "0.001", "--name", "caf\xe9", "--quiet", "--output",
                               (dir_ / "latin1").string()});
    ASSERT_EQ(latin1.exit_code, 0) << latin1.err;
    const auto report = nlohmann::json::parse(read_file(dir_ / "latin1" / "run.json"));  // throws if invalid
    EXPECT_EQ(report["scene"], "caf\xef\xbf\xbd");  // U+FFFD for the byte that is not UTF-8
}

TEST_F(Cli, ASecondRunIntoAFolderInUseIsRefusedAndTheFirstIsUntouched) {
    // The second starts once the first has written run.json (it holds the lock from before
    // then) and while it still has some 30,000 steps to go, seconds on any machine.
    const fs::path out = dir_ / "shared";
    const std::string report = sph::shell_quoted((out / "run.json").string());
    const std::string first = std::string(SPH_VIS_EXECUTABLE) +
                              " --case block-drop --T 3 --quiet --outputs energy positions --output " +
                              sph::shell_quoted(out.string()) + " & first=$!; i=0; until [ -e " + report +
                              " ] || [ $i -ge 2000 ]; do sleep 0.005; i=$((i+1)); done; ";
    const std::string second = std::string(SPH_VIS_EXECUTABLE) + " --case dam-break --T 0.01 --output " +
                               sph::shell_quoted(out.string()) + "; echo second=$? >&2; wait $first";
    const Result result = run("sh", {"-c", first + second});
    EXPECT_EQ(result.exit_code, 0) << result.err;  // the first run's
    EXPECT_NE(result.err.find("second=2"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(out.string() + ": another sph-vis run is writing there"), std::string::npos) << result.err;
    const std::string energy = read_file(out / "energy.txt");
    EXPECT_EQ(std::count(energy.begin(), energy.end(), '\n'), 30001);
    EXPECT_EQ(nlohmann::json::parse(read_file(out / "run.json"))["scene"], "block-drop");
}

TEST_F(Cli, ParticlesThatLeaveTheBoxAreExcludedAndTheRunGoesOn) {
    // Two particles far apart (no force between them, g = 0, no walls) moving at 5 m/s: the one
    // from x = 0.8 crosses x = 1 at t = 0.04 s, first outside after step 401 (x = 1.0005).
    const fs::path scene = dir_ / "leave.ini";
    std::ofstream(scene) << "point = 0.8 0.5\npoint = 0.1 0.5\nvelocity = 5 0\ng = 0\nwalls = none\nT = 0.1\n";
    const fs::path out = dir_ / "out";
    Result result = run({"--case", scene.string(), "--exclude", "true", "--quiet", "--output", out.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    std::istringstream excluded(read_file(out / "excluded.txt"));
    long step = 0, id = -1;
    double t = 0, x = 0, y = 0, vx = 0, vy = 0;
    ASSERT_TRUE(excluded >> step >> t >> id >> x >> y >> vx >> vy);
    EXPECT_EQ(step, 401);
    EXPECT_EQ(id, 0);
    EXPECT_NEAR(x, 0.8 + 5 * 0.0401, 1e-12);
    EXPECT_EQ(vx, 5.0);
    std::string more;
    EXPECT_FALSE(excluded >> more) << "only one particle left the box";
    // The other goes on to T: one line of output.txt, at 0.1 + 5 T.
    const auto rows = numeric_rows(read_file(out / "output.txt"), 2);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_NEAR(rows[0][0], 0.6, 1e-12);
    // Half the kinetic energy leaves with it, at the step it leaves.
    const auto energies = numeric_rows(read_file(out / "energy.txt"), 4);
    ASSERT_EQ(energies.size(), 1001u);
    EXPECT_DOUBLE_EQ(energies[401][1], 0.5 * energies[400][1]);
    const auto report = nlohmann::json::parse(read_file(out / "run.json"));
    EXPECT_EQ(report["particles"], 1);
    EXPECT_EQ(report["excluded_particles"], 1);
    // By default, today's behaviour: nobody is removed.
    const fs::path kept = dir_ / "kept";
    result = run({"--case", scene.string(), "--quiet", "--output", kept.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(numeric_rows(read_file(kept / "output.txt"), 2).size(), 2u);
    EXPECT_FALSE(fs::exists(kept / "excluded.txt"));
}

TEST_F(Cli, ABuildWithoutMpiRefusesToRunAsSeveralProcesses) {
    if (SPH_BUILT_WITH_MPI) GTEST_SKIP() << "this build has MPI: the MPI tests cover several ranks";
    // What mpirun -np 2 tells each process it starts: both would write the same files.
    const fs::path out = dir_ / "out";
    const Result result = run("OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 " SPH_VIS_EXECUTABLE,
                              {"--case", "one-particle", "--T", "0.01", "--output", out.string()});
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_NE(result.err.find("this build has no MPI"), std::string::npos) << result.err;
    EXPECT_FALSE(fs::exists(out));
    // Alone, or as the only process of a launcher, it runs.
    EXPECT_EQ(run("OMPI_COMM_WORLD_SIZE=1 " SPH_VIS_EXECUTABLE,
                  {"--case", "one-particle", "--T", "0.01", "--output", out.string(), "--quiet"})
                  .exit_code,
              0);
}

}  // namespace
