// sph-vis under mpirun: the same files on 1 to 4 ranks for every scene, and failures on one rank
// that end the whole job with one message naming the rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "command.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::read_file;
using sph::testing::Result;

class MpiCli : public sph::testing::CommandTest {
protected:
    Result run_on(int ranks, const std::vector<std::string>& args) const {
        return run(sph::testing::under_mpirun(SPH_MPIEXEC, ranks, SPH_VIS_EXECUTABLE), args);
    }
};

class IdenticalOnAnyNumberOfRanks : public MpiCli, public ::testing::WithParamInterface<const char*> {};

TEST_P(IdenticalOnAnyNumberOfRanks, EnergyPositionAndDiagnosticsFiles) {
    const std::string scene = GetParam();
    const bool large = scene == "dam-break" || scene == "block-drop" || scene == "droplet";
    // The water column: the consistent model on walls of dummy particles, 2,000 steps.
    const std::string T = scene == "water-column" ? "0.1" : large ? "0.3" : "0.5";
    for (int ranks = 1; ranks <= 4; ++ranks) {
        const fs::path out = dir_ / std::to_string(ranks);
        const Result result = run_on(ranks, {"--case", scene, "--T", T, "--outputs", "energy", "positions",
                                             "diagnostics", "--output", out.string(), "--quiet"});
        ASSERT_EQ(result.exit_code, 0) << result.err;
    }
    for (const char* file : {"energy.txt", "output.txt", "diagnostics.csv"}) {
        const std::string one = read_file(dir_ / "1" / file);
        EXPECT_GT(one.size(), 0u);
        for (int ranks = 2; ranks <= 4; ++ranks) {
            EXPECT_TRUE(one == read_file(dir_ / std::to_string(ranks) / file))
                << scene << ": " << file << " on " << ranks << " ranks differs from 1 rank";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, IdenticalOnAnyNumberOfRanks,
                         ::testing::Values("one-particle", "two-particles", "three-particles", "four-particles",
                                           "dam-break", "block-drop", "droplet", "water-column"),
                         [](const auto& info) {
                             std::string name = info.param;
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

std::size_t lines_with(const std::string& text, const std::string& needle) {
    std::size_t count = 0;
    for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++count;
    return count;
}

TEST_F(MpiCli, AnOutputFolderThatCannotBeMadeStopsEveryRank) {
    std::ofstream(dir_ / "blocker") << "a file where a folder should go\n";
    const Result result = run_on(2, {"--case", "dam-break", "--T", "0.01", "--quiet", "--output", (dir_ / "blocker" / "out").string()});
    EXPECT_EQ(result.exit_code, 1) << result.err;
    EXPECT_EQ(lines_with(result.err, "sph-vis: "), 1u) << result.err;
    EXPECT_EQ(lines_with(result.err, "sph-vis: rank 0 of 2: "), 1u) << result.err;
}

TEST_F(MpiCli, AWriteFailureMidRunStopsEveryRankWithOneMessage) {
    // A table on a full device: the write fails at the first flush, in the middle of the run, on
    // rank 0 only. The other rank must not be left waiting, whether the table's rows are made
    // alone (energy.txt) or with collective calls (diagnostics.csv: the walls' energy).
    for (const std::string table : {"energy.txt", "diagnostics.csv"}) {
        const fs::path out = dir_ / table;
        fs::create_directories(out);
        fs::create_symlink("/dev/full", out / table);
        const Result result = run_on(2, {"--case", "block-drop", "--T", "0.5", "--quiet", "--outputs", "energy",
                                         "positions", "diagnostics", "--output", out.string()});
        EXPECT_EQ(result.exit_code, 1) << result.err;
        EXPECT_EQ(lines_with(result.err, "sph-vis: "), 1u) << result.err;
        EXPECT_EQ(lines_with(result.err, "sph-vis: rank 0 of 2: "), 1u) << result.err;
        EXPECT_NE(result.err.find(table + ": write failed"), std::string::npos) << result.err;
        // The other outputs still finish, consistent with the state the run stopped at.
        const auto report = nlohmann::json::parse(read_file(out / "run.json"));
        EXPECT_EQ(report["outcome"], "failed");
        EXPECT_NE(report["failure"].get<std::string>().find(table + ": write failed"), std::string::npos);
        const std::string positions = read_file(out / "output.txt");
        EXPECT_EQ(std::count(positions.begin(), positions.end(), '\n'), 651);
    }
}

TEST_F(MpiCli, AdaptiveStepsAreTheSameOnAnyNumberOfRanks) {
    // The step comes from limits reduced over the ranks, so every rank takes the same one and
    // the files are those of one rank: for one particle crossing four ranks' strips (three own
    // nothing at any moment), and for the dam break.
    for (const auto& [scene, T] : {std::pair{"extreme/lone-particle", "0.5"}, {"dam-break", "0.1"}}) {
        for (const int ranks : {1, 4}) {
            const Result result = run_on(ranks, {"--case", scene, "--T", T, "--dt-mode", "adaptive", "--quiet",
                                                 "--outputs", "energy", "positions", "--output",
                                                 (dir_ / std::to_string(ranks)).string()});
            ASSERT_EQ(result.exit_code, 0) << result.err;
        }
        for (const char* file : {"energy.txt", "output.txt"}) {
            const std::string one = read_file(dir_ / "1" / file);
            EXPECT_GT(one.size(), 0u);
            EXPECT_TRUE(one == read_file(dir_ / "4" / file)) << scene << ": " << file << " differs on 4 ranks";
        }
        // So are the accuracy proxies and the limits' record: exact sums and reduced maxima.
        const auto one = nlohmann::json::parse(read_file(dir_ / "1" / "run.json"));
        const auto four = nlohmann::json::parse(read_file(dir_ / "4" / "run.json"));
        for (const char* key : {"error_proxies", "time_step_limits", "energy_check", "steps"}) {
            EXPECT_EQ(one[key], four[key]) << scene << ": run.json " << key << " differs on 4 ranks";
        }
    }
}

TEST_F(MpiCli, TheSecondOrderSchemeIsTheSameOnAnyNumberOfRanks) {
    // Its viscous prediction needs last step's accelerations of the halo copies too: they cross
    // with the particles, and the files stay those of one rank.
    for (const int ranks : {1, 3}) {
        const Result result = run_on(ranks, {"--case", "dam-break", "--T", "0.2", "--scheme", "second-order", "--quiet",
                                             "--outputs", "energy", "positions", "--output",
                                             (dir_ / std::to_string(ranks)).string()});
        ASSERT_EQ(result.exit_code, 0) << result.err;
    }
    for (const char* file : {"energy.txt", "output.txt"}) {
        EXPECT_TRUE(read_file(dir_ / "1" / file) == read_file(dir_ / "3" / file)) << file << " differs on 3 ranks";
    }
}

TEST_F(MpiCli, ThreadsInsideRanksWriteTheFilesOfOneThreadOnOneRank) {
    // 25,600 particles: 3 threads share one rank in 3 bands of rows, and 2 ranks of 12,800 in 2
    // each (at least 4096 particles a band); the second-order scheme carries accelerations too.
    for (const char* scheme : {"coursework", "second-order"}) {
        const auto run_with = [&](int ranks, const char* threads) {
            const fs::path out = dir_ / (std::string(scheme) + "-" + std::to_string(ranks) + "x" + threads);
            const Result result = run_on(ranks, {"--case", "dam-break", "--h", "0.00125", "--dt", "1.25e-5", "--T",
                                                 "0.0005", "--scheme", scheme, "--threads", threads, "--quiet",
                                                 "--outputs", "energy", "positions", "--output", out.string()});
            EXPECT_EQ(result.exit_code, 0) << result.err;
            EXPECT_EQ(nlohmann::json::parse(read_file(out / "run.json"))["threads_per_rank"], std::atoi(threads));
            return out;
        };
        const fs::path one = run_with(1, "1");
        for (const fs::path& other : {run_with(1, "3"), run_with(2, "2")}) {
            for (const char* file : {"energy.txt", "output.txt"}) {
                const std::string expected = read_file(one / file);
                EXPECT_GT(expected.size(), 0u);
                EXPECT_TRUE(expected == read_file(other / file)) << other.filename() << ": " << file << " differs";
            }
        }
    }
}

TEST_F(MpiCli, AnUnstableRunStopsEveryRankWithOneDiagnosis) {
    const Result result = run_on(3, {"--case", "stiff/syrup", "--quiet", "--outputs", "energy", "positions",
                                     "--output", (dir_ / "out").string()});
    EXPECT_EQ(result.exit_code, 4) << result.err;
    EXPECT_EQ(lines_with(result.err, "unstable at step"), 1u) << result.err;
    // The last good state, whole and finite, from every rank.
    const std::string positions = read_file(dir_ / "out" / "output.txt");
    EXPECT_EQ(std::count(positions.begin(), positions.end(), '\n'), 400);
    EXPECT_EQ(positions.find("nan"), std::string::npos);
}

TEST_F(MpiCli, BadInputIsOneLineFromOneRank) {
    const Result result = run_on(3, {"--case", "dam-break", "--h", "-1", "--output", (dir_ / "out").string()});
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_EQ(lines_with(result.err, "sph-vis: "), 1u) << result.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(MpiCli, ACheckpointWrittenOnTwoRanksContinuesOnThreeToTheSameBits) {
    const std::vector<std::string> scene = {"--case", "block-drop", "--scheme", "second-order", "--quiet",
                                            "--outputs", "energy", "positions"};
    const auto with = [&scene](std::vector<std::string> more) {
        more.insert(more.begin(), scene.begin(), scene.end());
        return more;
    };
    const fs::path whole = dir_ / "whole", part = dir_ / "part";
    ASSERT_EQ(run_on(1, with({"--T", "0.5", "--output", whole.string()})).exit_code, 0);
    Result result = run_on(2, with({"--T", "0.2", "--checkpoint-every", "1000", "--output", part.string()}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    result = run_on(3, with({"--T", "0.5", "--restart", part.string()}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    for (const char* file : {"energy.txt", "output.txt"}) {
        EXPECT_TRUE(read_file(whole / file) == read_file(part / file)) << file << " differs";
    }
    EXPECT_EQ(nlohmann::json::parse(read_file(part / "run.json"))["ranks"], 3);
}

// A wider kernel (smoothing-ratio 2: about 50 neighbours, walls of four layers) keeps the same
// bits on any number of ranks and across a restart: two ranks stopped halfway and continued on
// three make the one-rank run's files. Its checkpoint holds the ratio, so that a restart of the
// case without it is refused as another scene.
TEST_F(MpiCli, AWiderKernelIsTheSameOnAnyNumberOfRanksAndAcrossARestart) {
    const std::vector<std::string> scene = {"--case", "water-column", "--quiet", "--outputs", "energy", "positions"};
    const auto with = [&scene](std::vector<std::string> more) {
        more.insert(more.begin(), scene.begin(), scene.end());
        return more;
    };
    const fs::path whole = dir_ / "whole", split = dir_ / "split", part = dir_ / "part";
    ASSERT_EQ(run_on(1, with({"--T", "0.04", "--smoothing-ratio", "2", "--output", whole.string()})).exit_code, 0);
    Result result = run_on(3, with({"--T", "0.04", "--smoothing-ratio", "2", "--output", split.string()}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    result = run_on(2, with({"--T", "0.02", "--smoothing-ratio", "2", "--checkpoint-every", "100", "--output",
                             part.string()}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    result = run_on(1, with({"--T", "0.04", "--restart", part.string()}));
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_NE(result.err.find("smoothing-ratio (2) is only there"), std::string::npos) << result.err;
    result = run_on(3, with({"--T", "0.04", "--smoothing-ratio", "2", "--restart", part.string()}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(nlohmann::json::parse(read_file(part / "run.json"))["consistent_model"]["smoothing_ratio"], 2.0);
    for (const char* file : {"energy.txt", "output.txt"}) {
        EXPECT_TRUE(read_file(whole / file) == read_file(split / file)) << file << " differs on 3 ranks";
        EXPECT_TRUE(read_file(whole / file) == read_file(part / file)) << file << " differs after the restart";
    }
    // And the wider kernel is not the default's: the same scene at 1.3 gives other energies.
    ASSERT_EQ(run_on(1, with({"--T", "0.04", "--output", (dir_ / "default").string()})).exit_code, 0);
    EXPECT_FALSE(read_file(whole / "energy.txt") == read_file(dir_ / "default" / "energy.txt"));
}

TEST_F(MpiCli, SigtermToMpirunStopsEveryRankAtOneStepWithACheckpointThatContinues) {
    const fs::path part = dir_ / "part";
    const std::string start = sph::testing::under_mpirun(SPH_MPIEXEC, 2, SPH_VIS_EXECUTABLE) +
                              " --case dam-break --T 50 --quiet --outputs energy positions --output " +
                              sph::shell_quoted(part.string());
    // mpirun passes SIGTERM on to every rank (and itself then exits 1, as Open MPI does for a
    // job it was told to end); the ranks stop together after the same step.
    const Result stopped = run("sh", {"-c", sph::testing::sigterm_once_written(start, part / "energy.txt")});
    EXPECT_EQ(lines_with(stopped.err, "continue with --restart"), 1u) << stopped.err;
    EXPECT_EQ(lines_with(stopped.err, "exit=1"), 1u) << stopped.err;  // mpirun's own, when told to end a job
    const auto report = nlohmann::json::parse(read_file(part / "run.json"));
    ASSERT_EQ(report["outcome"], "interrupted") << stopped.err;
    const double stopped_at = report["simulated_time_s"];
    char T[32];
    std::snprintf(T, sizeof T, "%.4f", stopped_at + 0.2);
    const std::vector<std::string> rest = {"--case", "dam-break", "--T", T, "--quiet", "--outputs", "energy", "positions"};
    auto args = rest;
    args.insert(args.end(), {"--restart", part.string()});
    const Result continued = run_on(2, args);
    ASSERT_EQ(continued.exit_code, 0) << continued.err;
    args = rest;
    args.insert(args.end(), {"--output", (dir_ / "whole").string()});
    ASSERT_EQ(run_on(1, args).exit_code, 0);
    for (const char* file : {"energy.txt", "output.txt"}) {
        EXPECT_TRUE(read_file(dir_ / "whole" / file) == read_file(part / file)) << file << " differs";
    }
}

TEST_F(MpiCli, ACaseFileThatOneRankCannotReadStopsEveryRankWithOneLine) {
    // Two ranks in two working folders, of which only the first holds the case file: rank 1
    // fails alone, and rank 0 must not go on into a collective that rank 1 never joins.
    const fs::path seen = dir_ / "seen", unseen = dir_ / "unseen";
    fs::create_directories(seen);
    fs::create_directories(unseen);
    std::ofstream(seen / "scene.ini") << "point = 0.5 0.5\nT = 0.01\n";
    const std::string program = std::string(SPH_VIS_EXECUTABLE) + " --case ./scene.ini --quiet --output " +
                                sph::shell_quoted((dir_ / "out").string());
    const std::string mpmd = sph::testing::under_mpirun(SPH_MPIEXEC, 1, "--wdir " + sph::shell_quoted(seen.string()) +
                                                                            " " + program) +
                             " : -np 1 --wdir " + sph::shell_quoted(unseen.string()) + " " + program;
    const Result result = run("timeout 60 " + mpmd, {});
    EXPECT_EQ(lines_with(result.err, "sph-vis: "), 1u) << result.err;
    EXPECT_EQ(lines_with(result.err, "sph-vis: rank 1 of 2: "), 1u) << result.err;
    EXPECT_NE(result.err.find("scene.ini"), std::string::npos) << result.err;
    EXPECT_NE(result.exit_code, 124) << "the ranks were left waiting for each other";
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(MpiCli, ExclusionsAreTheSameOnAnyNumberOfRanksAndAcrossARestart) {
    // With no walls the dam break falls out of the box from step 442 on.
    const std::vector<std::string> scene = {"--case", "dam-break", "--walls", "none", "--exclude", "true", "--quiet",
                                            "--outputs", "energy", "positions"};
    const auto with = [&scene](std::vector<std::string> more) {
        more.insert(more.begin(), scene.begin(), scene.end());
        return more;
    };
    for (const int ranks : {1, 3}) {
        const Result result = run_on(ranks, with({"--T", "0.1", "--output", (dir_ / std::to_string(ranks)).string()}));
        ASSERT_EQ(result.exit_code, 0) << result.err;
    }
    ASSERT_EQ(run_on(1, with({"--T", "0.06", "--checkpoint-every", "1000", "--output", (dir_ / "part").string()})).exit_code, 0);
    ASSERT_EQ(run_on(2, with({"--T", "0.1", "--restart", (dir_ / "part").string()})).exit_code, 0);
    const std::string excluded = read_file(dir_ / "1" / "excluded.txt");
    EXPECT_GT(std::count(excluded.begin(), excluded.end(), '\n'), 20);
    for (const char* file : {"energy.txt", "output.txt", "excluded.txt"}) {
        EXPECT_TRUE(read_file(dir_ / "1" / file) == read_file(dir_ / "3" / file)) << file << ": 3 ranks differ";
        EXPECT_TRUE(read_file(dir_ / "1" / file) == read_file(dir_ / "part" / file)) << file << ": the restart differs";
    }
}

}  // namespace
