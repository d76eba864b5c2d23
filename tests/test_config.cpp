// The loader's answers to good and bad input: overrides, and one clear error per mistake that
// names the file, line or key and what was expected.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <fstream>

#include "sph/io/run_config.hpp"
#include "sph/io/run_estimate.hpp"

namespace sph {
namespace {

std::string error_of(const std::vector<std::string>& args) {
    try {
        load_run_config(args);
    } catch (const ConfigError& error) {
        return error.what();
    }
    return "";
}

// A case file in a temporary folder, removed at the end of the test.
class CaseFile {
public:
    explicit CaseFile(const std::string& text)
        : path_(std::filesystem::temp_directory_path() /
                ("sph-test-" + std::to_string(counter_++) + "-" + std::to_string(::getpid()) + ".ini")) {
        std::ofstream(path_) << text;
    }
    ~CaseFile() { std::filesystem::remove(path_); }
    std::string path() const { return path_.string(); }

private:
    static inline int counter_ = 0;
    std::filesystem::path path_;
};

constexpr const char* valid_scene = "# a comment\nk = 2000\nh = 0.01\nT = 0.1\npoint = 0.5 0.5\n";

TEST(Config, CommandLineOverridesTheCaseFile) {
    CaseFile file(valid_scene);
    const RunConfig config = load_run_config({"--case", file.path(), "--T", "0.5", "--k", "3000"});
    EXPECT_EQ(config.scene.params.T, 0.5);
    EXPECT_EQ(config.scene.params.k, 3000.0);
    EXPECT_EQ(config.scene.params.h, 0.01);
    EXPECT_EQ(config.scene.params.mu, 1.0);  // not named anywhere: model.md's default
    EXPECT_EQ(config.output_dir, std::filesystem::path("output") / config.scene.name);
}

TEST(Config, CourseworkFlagsAndNamesFindTheScenes) {
    EXPECT_EQ(load_run_config({"--ic-droplet"}).scene.name, "droplet");
    EXPECT_EQ(load_run_config({"--case", "dam-break", "--output", "/tmp/x"}).output_dir, "/tmp/x");
    EXPECT_EQ(load_run_config({"--case", "block-drop"}).scene.particles.blocks.size(), 1u);
}

TEST(Config, SceneKeysSelectTermsWallsAndOutputs) {
    CaseFile file(std::string(valid_scene) + "terms = pressure gravity\nwalls = approach\noutputs = energy\n");
    const Scene scene = load_run_config({"--case", file.path()}).scene;
    EXPECT_TRUE(scene.terms.has(Term::pressure));
    EXPECT_FALSE(scene.terms.has(Term::viscosity));
    EXPECT_TRUE(scene.terms.has(Term::gravity));
    EXPECT_EQ(scene.walls, WallMode::approach);
    EXPECT_TRUE(scene.outputs.has(Output::energy));
    EXPECT_FALSE(scene.outputs.has(Output::positions));
}

TEST(Config, UnknownOptionsAndKeysAreNamed) {
    EXPECT_EQ(error_of({"--case", "dam-break", "--bogus", "1"}), "command line: unknown option '--bogus'");
    EXPECT_NE(error_of({"--case", "dam-break", "--m", "1"}).find("unknown option '--m'"), std::string::npos)
        << "abbreviations must not be guessed";
    CaseFile file(std::string(valid_scene) + "viscosty = 2\n");
    EXPECT_EQ(error_of({"--case", file.path()}), file.path() + ":6: unknown key 'viscosty'");
}

TEST(Config, MalformedValuesNameTheKeyAndWhatWasExpected) {
    CaseFile file("k = abc\npoint = 0.5 0.5\n");
    const std::string message = error_of({"--case", file.path()});
    EXPECT_NE(message.find(file.path() + ":1"), std::string::npos) << message;
    EXPECT_NE(message.find("'k'"), std::string::npos) << message;
    EXPECT_NE(message.find("'abc' is not a number"), std::string::npos) << message;

    CaseFile points("point = 0.5\n");
    EXPECT_NE(error_of({"--case", points.path()}).find("key 'point': expected groups of 2 numbers"), std::string::npos);
    CaseFile word("point = 0.5 half\n");
    EXPECT_NE(error_of({"--case", word.path()}).find("'half' is not a number"), std::string::npos);
    CaseFile walls(std::string(valid_scene) + "walls = sticky\n");
    EXPECT_NE(error_of({"--case", walls.path()}).find("'sticky' is not one of clamp, approach, none or dummy-particles"),
              std::string::npos);
    CaseFile terms(std::string(valid_scene) + "terms = pressure magic\n");
    EXPECT_NE(error_of({"--case", terms.path()}).find(":6: key 'terms': 'magic' is not one of pressure, viscosity or gravity"),
              std::string::npos);
    EXPECT_EQ(error_of({"--case", "dam-break", "--dt", "fast"}), "command line: --dt: key 'dt': 'fast' is not a number");
    // A word-valued key names where its value came from: the file's line, or the command line.
    CaseFile mode(std::string(valid_scene) + "dt-mode = quick\n");
    EXPECT_EQ(error_of({"--case", mode.path()}).rfind(mode.path() + ":", 0), 0u);
    EXPECT_NE(error_of({"--case", mode.path()}).find("'quick' is not one of fixed or adaptive"), std::string::npos);
    for (const char* key : {"--dt-mode", "--scheme", "--walls", "--color-by"}) {
        const std::string message = error_of({"--case", "dam-break", key, "sideways"});
        EXPECT_EQ(message.rfind(std::string("command line: ") + key + ":", 0), 0u) << message;
    }
}

TEST(Config, ImpossibleValuesAreRejectedWithTheirKey) {
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--h", "0"}, "command line: --h: h = 0 is impossible"},
        {{"--h", "-0.01"}, "command line: --h: h = -0.01 is impossible"},
        {{"--dt", "0"}, "command line: --dt: dt = 0 is impossible"},
        {{"--dt", "-1e-4"}, "command line: --dt: dt = -0.0001 is impossible"},
        {{"--T", "-1"}, "command line: --T: T = -1 is impossible"},
        {{"--e", "1.5"}, "command line: --e: e = 1.5 is impossible"},
        {{"--e", "-0.1"}, "command line: --e: e = -0.1 is impossible"},
        {{"--k", "nan"}, "command line: --k: k = nan is impossible (expected a finite number)"},
        {{"--mu", "inf"}, "command line: --mu: mu = inf is impossible (expected a finite number)"},
    };
    for (const auto& [extra, expected] : cases) {
        std::vector<std::string> args = {"--case", "dam-break"};
        args.insert(args.end(), extra.begin(), extra.end());
        const std::string message = error_of(args);
        EXPECT_EQ(message.substr(0, expected.size()), expected) << message;
    }
    CaseFile file("h = -1\npoint = 0.5 0.5\n");
    EXPECT_EQ(error_of({"--case", file.path()}).substr(0, file.path().size() + 3), file.path() + ":1:");
    CaseFile outside("point = 1.5 0.5\n");
    EXPECT_NE(error_of({"--case", outside.path()}).find("lies outside the box"), std::string::npos);
    CaseFile empty("k = 2000\n");
    EXPECT_NE(error_of({"--case", empty.path()}).find("has no particles"), std::string::npos);
}

TEST(Config, ScenesThatCannotBeMadeAreRejected) {
    // Clipped to the walls, this block holds nothing.
    EXPECT_NE(error_of({"--case", "dam-break", "--block", "0", "0.005", "0", "1"}).find("fall outside the walls"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "droplet", "--disc", "0.5", "0.5", "5"}).find("radius 0 <= R <= 1"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "droplet", "--disc", "3", "0.5", "0.1"}).find("outside the box"), std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--spacing", "1e-6"}).find("particles (at most 50000000)"), std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--h", "1e-10"}).find("<= h < 0.5 [m]: at most 1e5 cells"), std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--seed", "-1"}).find("'-1' is not a whole number"), std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--blow-up-energy", "0"}).find("blow-up-energy"), std::string::npos);
    EXPECT_EQ(load_run_config({"--case", "dam-break", "--seed", "18446744073709551615"}).scene.particles.seed,
              18446744073709551615ull);
}

TEST(Config, WordsThatAreNoOptionAndKeysGivenTwiceAreRefused) {
    // Neither may be dropped or replaced silently.
    EXPECT_EQ(error_of({"--case", "dam-break", "--T", "0.01", "0.5"}),
              "command line: unexpected word '0.5' (options are written --key value)");
    // -h is help, never the smoothing length: "-h 0.02" is refused, not run with h = 0.02.
    EXPECT_NE(error_of({"--case", "dam-break", "-h", "0.02"}).find("unexpected word '0.02'"), std::string::npos);
    EXPECT_EQ(error_of({"--case", "dam-break", "--T", "1", "--T", "2"}), "command line: --T: key 'T' given more than once");
    CaseFile twice("point = 0.5 0.5\nk = 1\nk = 2\n");
    EXPECT_EQ(error_of({"--case", twice.path()}), twice.path() + ":3: key 'k' given more than once");
    CaseFile section("[scene]\npoint = 0.5 0.5\n");
    EXPECT_NE(error_of({"--case", section.path()}).find(section.path() + ":1: sections are not part of"),
              std::string::npos);
    // Repeatable keys gather every line; the command line replaces the file's.
    CaseFile points("point = 0.5 0.5\npoint = 0.25 h\n");
    EXPECT_EQ(load_run_config({"--case", points.path()}).scene.particles.points.size(), 2u);
    EXPECT_EQ(load_run_config({"--case", points.path(), "--point", "0.1", "0.1"}).scene.particles.points.size(), 1u);
}

TEST(Config, MissingOrAmbiguousScenes) {
    EXPECT_NE(error_of({}).find("no scene given"), std::string::npos);
    EXPECT_NE(error_of({"--case", "no-such-scene"}).find("no scene of that name"), std::string::npos);
    EXPECT_NE(error_of({"--case", "/nonexistent/x.ini"}).find("no such file"), std::string::npos);
    EXPECT_NE(error_of({"--ic-droplet", "--ic-dam-break"}).find("more than one scene"), std::string::npos);
}

TEST(Config, HelpNeedsNoScene) {
    const RunConfig config = load_run_config({"--help"});
    EXPECT_TRUE(config.help);
    EXPECT_NE(config.help_text.find("--case"), std::string::npos);
    EXPECT_NE(config.help_text.find("--dt"), std::string::npos);
}

TEST(RunEstimate, MemoryAndFilesFollowTheSceneAndARunThatCannotFitIsRefused) {
    const Scene scene = load_run_config({"--case", "block-drop", "--frame-every", "50"}).scene;
    const RunEstimate one = estimate_run(scene, 1, 1);
    EXPECT_EQ(one.particles, 651u);
    EXPECT_EQ(one.outputs, 20000u);
    EXPECT_EQ(one.frames, 20000u / 50 + 2);
    EXPECT_EQ(one.columns, 101u);
    EXPECT_EQ(one.rows, 101u);
    // Four ranks on this machine are four processes, each with its strips; the particles are shared.
    const RunEstimate four = estimate_run(scene, 4, 4);
    EXPECT_GT(four.memory_bytes, one.memory_bytes);
    EXPECT_EQ(four.disk_bytes, one.disk_bytes);
    EXPECT_NO_THROW(check_resources(one, "output/block-drop", true));
    RunEstimate huge = one;
    huge.memory_bytes = 1e30;
    try {
        check_resources(huge, "output/block-drop", true);
        ADD_FAILURE() << "a run of 1e30 bytes of memory was let through";
    } catch (const ConfigError& error) {
        EXPECT_NE(std::string(error.what()).find("the run would need about 1e+15 PB of memory"), std::string::npos)
            << error.what();
    }
    huge = one;
    huge.disk_bytes = 1e30;
    EXPECT_THROW(check_resources(huge, "output/block-drop", true), ConfigError);
    EXPECT_NO_THROW(check_resources(huge, "output/block-drop", false));  // the ranks that do not write
    EXPECT_EQ(bytes_text(999), "999 bytes");
    EXPECT_EQ(bytes_text(1.5e9), "1.5 GB");
}

TEST(Config, TheConsistentModelsKeysAreRefusedInTheCourseworkModelAndOutOfRange) {
    EXPECT_NE(error_of({"--case", "dam-break", "--c0", "30"}).find("'c0' belongs to model = consistent"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--model", "consistent", "--alpha", "-1"}).find("alpha = -1"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--model", "consistent", "--background-pressure", "nan"})
                  .find("background-pressure"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--model", "fluid"}).find("one of coursework or consistent"),
              std::string::npos);
}

TEST(Config, TheDensityDiffusionNeedsContinuityDensity) {
    const auto scene_of = [](std::vector<std::string> extra) {
        std::vector<std::string> args = {"--case", "dam-break", "--model", "consistent"};
        args.insert(args.end(), extra.begin(), extra.end());
        return load_run_config(args).scene.consistent;
    };
    EXPECT_EQ(scene_of({}).density, DensityMode::continuity);
    EXPECT_EQ(scene_of({}).delta, 0.1);
    // Summation has no diffusion unless one is asked for, which is then refused.
    EXPECT_EQ(scene_of({"--density", "summation"}).delta, 0.0);
    EXPECT_EQ(scene_of({"--density", "summation", "--delta", "0"}).delta, 0.0);
    EXPECT_EQ(error_of({"--case", "dam-break", "--model", "consistent", "--density", "summation", "--delta", "0.1"}),
              "command line: --delta: delta = 0.1 diffuses the continuity equation's density; density = summation has "
              "none (give delta = 0, or density = continuity)");
    EXPECT_NE(error_of({"--case", "dam-break", "--model", "consistent", "--delta", "2"}).find("0 <= delta <= 1"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--model", "consistent", "--density", "kernel"})
                  .find("one of continuity or summation"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--delta", "0.1"}).find("'delta' belongs to model = consistent"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--density", "summation"}).find("'density' belongs to model = consistent"),
              std::string::npos);
}

TEST(Config, WallsOfDummyParticlesBelongToTheConsistentModel) {
    EXPECT_NE(error_of({"--case", "dam-break", "--walls", "dummy-particles"})
                  .find("walls = dummy-particles belongs to model = consistent"),
              std::string::npos);
    EXPECT_NE(error_of({"--case", "dam-break", "--wall-slip", "no-slip"}).find("'wall-slip' belongs to model = consistent"),
              std::string::npos);
}

}  // namespace
}  // namespace sph
