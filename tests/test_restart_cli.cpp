// Checkpoints and restarts as a user meets them: a run stopped part-way (by its T, or by a signal)
// and continued with --restart writes the same energy.txt and output.txt as one that never
// stopped; a checkpoint that cannot be continued is refused in one line, with nothing touched.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "scheme_cases.hpp"
#include "sph/io/text.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::read_file;
using sph::testing::Result;

class Restart : public sph::testing::CommandTest {
protected:
    Result sph_vis(const std::vector<std::string>& args) const { return run(SPH_VIS_EXECUTABLE, args); }

    // The tables of `a` and `b`, byte for byte (diagnostics.csv when `a` has one).
    void expect_same_outputs(const fs::path& a, const fs::path& b) const {
        for (const char* file : {"energy.txt", "output.txt", "diagnostics.csv"}) {
            if (std::string(file) == "diagnostics.csv" && !fs::exists(a / file)) continue;
            const std::string first = read_file(a / file);
            EXPECT_GT(first.size(), 0u) << file;
            EXPECT_TRUE(first == read_file(b / file)) << file << " differs after the restart";
        }
    }
};

using Case = sph::testing::SchemeCase;

class RestartSchemes : public Restart, public ::testing::WithParamInterface<Case> {};

TEST_P(RestartSchemes, ADamBreakStoppedAt40PercentAndExtendedToItsTIsTheUninterruptedRun) {
    const std::vector<std::string> scene = {"--case",   "dam-break",      "--scheme", GetParam().scheme, "--dt-mode",
                                            GetParam().mode, "--outputs", "energy",   "positions",      "diagnostics",
                                            "--quiet"};
    const auto with = [&scene](std::vector<std::string> more) {
        more.insert(more.begin(), scene.begin(), scene.end());
        return more;
    };
    const fs::path whole = dir_ / "whole", part = dir_ / "part";
    ASSERT_EQ(sph_vis(with({"--output", whole.string()})).exit_code, 0);
    // T = 0.8 of 2 s, with checkpoints every 2000 output times and of the final state.
    Result result = sph_vis(with({"--output", part.string(), "--T", "0.8", "--checkpoint-every", "2000"}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    ASSERT_TRUE(fs::exists(part / "checkpoint" / "state.ckpt"));
    result = sph_vis(with({"--restart", part.string()}));  // T back to the scene's 2 s
    ASSERT_EQ(result.exit_code, 0) << result.err;
    expect_same_outputs(whole, part);
    const auto report = nlohmann::json::parse(read_file(part / "run.json"));
    EXPECT_EQ(report["outcome"], "completed");
    EXPECT_EQ(report["restarted_from"]["simulated_time_s"], 0.8);
    EXPECT_EQ(report["steps"], nlohmann::json::parse(read_file(whole / "run.json"))["steps"]);
}

INSTANTIATE_TEST_SUITE_P(Schemes, RestartSchemes,
                         ::testing::Values(Case{"coursework", "fixed"}, Case{"second-order", "adaptive"}),
                         sph::testing::scheme_case_name);

TEST_F(Restart, TheConsistentModelOnDummyWallsContinuesToTheSameBitsAndIsNotTheCourseworksScene) {
    // The water column to 0.06 s, and stopped at 0.024 s then extended: the same files. Its
    // densities follow from the positions again, the walls' fields from the fluid.
    const std::vector<std::string> scene = {"--case", "water-column", "--outputs", "energy", "positions", "--quiet"};
    const auto with = [&scene](std::vector<std::string> more) {
        more.insert(more.begin(), scene.begin(), scene.end());
        return more;
    };
    const fs::path whole = dir_ / "whole", part = dir_ / "part";
    ASSERT_EQ(sph_vis(with({"--output", whole.string(), "--T", "0.06"})).exit_code, 0);
    Result result = sph_vis(with({"--output", part.string(), "--T", "0.024", "--checkpoint-every", "1000"}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    result = sph_vis(with({"--restart", part.string(), "--T", "0.06"}));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    expect_same_outputs(whole, part);
    // A consistent dam break's checkpoint is not one of the coursework's dam break, whose keys are the same.
    const fs::path consistent = dir_ / "consistent";
    result = sph_vis({"--case", "dam-break", "--model", "consistent", "--T", "0.01", "--checkpoint-every", "50",
                      "--outputs", "energy", "--quiet", "--output", consistent.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    result = sph_vis({"--case", "dam-break", "--restart", consistent.string(), "--T", "0.02", "--quiet"});
    EXPECT_EQ(result.exit_code, 2);
    EXPECT_NE(result.err.find("written for another scene"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find("model (consistent) is only there"), std::string::npos) << result.err;
}

TEST_F(Restart, SigtermStopsWithExit5AndACheckpointThatContinuesToTheSameBits) {
    const fs::path part = dir_ / "part";
    // A long run, stopped once its energies reach the disk.
    const std::string start = std::string(SPH_VIS_EXECUTABLE) +
                              " --case dam-break --T 50 --quiet --outputs energy positions --output " +
                              sph::shell_quoted(part.string());
    const Result stopped = run("sh", {"-c", sph::testing::sigterm_once_written(start, part / "energy.txt")});
    ASSERT_NE(stopped.err.find("exit=5"), std::string::npos) << stopped.err;
    EXPECT_NE(stopped.err.find("continue with --restart"), std::string::npos) << stopped.err;
    const auto report = nlohmann::json::parse(read_file(part / "run.json"));
    EXPECT_EQ(report["outcome"], "interrupted");
    const double stopped_at = report["simulated_time_s"];
    ASSERT_GT(stopped_at, 0.0);
    ASSERT_LT(stopped_at, 50.0);
    // energy.txt ends with whole lines: the one of the state the checkpoint keeps is the last.
    const std::string lines = read_file(part / "energy.txt");
    ASSERT_EQ(lines.back(), '\n');

    // Continued to 0.3 s past the stop, and compared with a run that goes there in one go.
    char T[32];
    std::snprintf(T, sizeof T, "%.4f", stopped_at + 0.3);
    const Result continued = sph_vis({"--case", "dam-break", "--T", T, "--quiet", "--outputs", "energy", "positions",
                                      "--restart", part.string()});
    ASSERT_EQ(continued.exit_code, 0) << continued.err;
    const fs::path whole = dir_ / "whole";
    ASSERT_EQ(sph_vis({"--case", "dam-break", "--T", T, "--quiet", "--outputs", "energy", "positions", "--output",
                       whole.string()})
                  .exit_code,
              0);
    expect_same_outputs(whole, part);
}

TEST_F(Restart, ACheckpointThatCannotBeContinuedIsOneLineExit2AndTouchesNothing) {
    const fs::path part = dir_ / "part";
    ASSERT_EQ(sph_vis({"--case", "dam-break", "--T", "0.05", "--checkpoint-every", "100", "--quiet", "--outputs",
                       "energy", "positions", "--output", part.string()})
                  .exit_code,
              0);
    const fs::path file = part / "checkpoint" / "state.ckpt";
    const std::string good = read_file(file);
    const std::string energy = read_file(part / "energy.txt");
    const auto write = [&file](const std::string& bytes) { std::ofstream(file, std::ios::binary) << bytes; };
    struct Refused {
        std::string bytes;
        std::vector<std::string> args;
        std::string says;
    };
    std::string flipped = good;
    flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 1);
    std::string other_version = good;
    other_version[19] = 9;
    const std::vector<Refused> cases = {
        {good, {"--case", "block-drop"}, "written for another scene (block is"},
        {good, {"--case", "dam-break", "--mu", "2"}, "written for another scene (mu is 1 there, 2 here)"},
        {good, {"--case", "dam-break", "--T", "0.01"}, "T = 0.01 s: before the time of the checkpoint, t = 0.05 s"},
        {good.substr(0, good.size() / 3), {"--case", "dam-break"}, "cut short"},
        {flipped, {"--case", "dam-break"}, "corrupt"},
        {other_version, {"--case", "dam-break"}, "checkpoint version 9; this sph-vis reads version 2"},
    };
    for (const Refused& c : cases) {
        write(c.bytes);
        std::vector<std::string> args = c.args;
        args.insert(args.end(), {"--restart", part.string()});
        const Result result = sph_vis(args);
        EXPECT_EQ(result.exit_code, 2) << result.err;
        EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << "more than one line: " << result.err;
        EXPECT_NE(result.err.find(c.says), std::string::npos) << result.err;
        EXPECT_TRUE(read_file(part / "energy.txt") == energy) << "energy.txt changed by a refused restart";
    }
    const Result nowhere = sph_vis({"--case", "dam-break", "--restart", (dir_ / "nowhere").string()});
    EXPECT_EQ(nowhere.exit_code, 2);
    EXPECT_NE(nowhere.err.find("no checkpoint there"), std::string::npos) << nowhere.err;
}

}  // namespace
