// The stiff and extreme scenes of cases/stiff and cases/extreme, run as a user would: in adaptive
// mode each completes with finite files, every particle inside the walls and no energy gained
// beyond what the initial compression held plus discretisation error; with the coursework's fixed
// dt = 1e-4 each completes or stops with the blow-up diagnosis, as cases/README.md says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::read_file;
using sph::testing::Result;

// Every number of a whitespace-separated file, checking that each is finite.
std::vector<std::vector<double>> finite_rows(const fs::path& file) {
    std::vector<std::vector<double>> rows;
    std::istringstream lines(read_file(file));
    for (std::string line; std::getline(lines, line);) {
        std::istringstream fields(line);
        std::vector<double> row;
        for (std::string word; fields >> word;) {
            const double value = std::strtod(word.c_str(), nullptr);
            EXPECT_TRUE(std::isfinite(value)) << file << ": '" << word << "' in '" << line << "'";
            row.push_back(value);
        }
        rows.push_back(row);
    }
    return rows;
}

struct SceneCase {
    const char* name;
    bool fixed_dt_completes;  ///< false: stops with the diagnosis (exit 4)
};
// Test names and logs show the scene, not the struct's bytes.
void PrintTo(const SceneCase& scene, std::ostream* out) { *out << scene.name; }

class Scenes : public sph::testing::CommandTest, public ::testing::WithParamInterface<SceneCase> {
protected:
    // The checks every finished or stopped run must pass: finite files, particles in the box.
    nlohmann::json check_outputs(const fs::path& out) {
        const auto report = nlohmann::json::parse(read_file(out / "run.json"));
        const double h = report["parameters"]["h"];
        const auto positions = finite_rows(out / "output.txt");
        EXPECT_EQ(positions.size(), report["particles"].get<std::size_t>());
        for (const auto& p : positions) {
            EXPECT_TRUE(p.size() == 2 && p[0] >= h && p[0] <= 1 - h && p[1] >= h && p[1] <= 1 - h)
                << out << ": a particle outside the walls at " << p[0] << " " << p[1];
        }
        const auto energies = finite_rows(out / "energy.txt");
        EXPECT_GE(energies.size(), 1u);
        return report;
    }
};

TEST_P(Scenes, AdaptiveStepsCompleteWithTheExpectedPhysics) {
    const fs::path out = dir_ / "adaptive";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", GetParam().name, "--dt-mode", "adaptive", "--output",
                                                   out.string(), "--quiet", "--outputs", "energy", "positions"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const auto report = check_outputs(out);
    EXPECT_EQ(report["outcome"], "completed");
    const auto energies = finite_rows(out / "energy.txt");
    // One line per output time, as in fixed mode: t = n dt.
    const double dt = report["parameters"]["dt"], T = report["parameters"]["T"];
    ASSERT_EQ(energies.size(), static_cast<std::size_t>(std::lround(T / dt)) + 1);
    for (std::size_t n = 0; n < energies.size(); ++n) ASSERT_DOUBLE_EQ(energies[n][0], n * dt);
    // Walls and viscosity only take energy: after the first step (whose walls may move particles
    // started beyond the wall lines) E_k + E_p may rise by what compression stored then, plus the
    // time-discretisation error. sph-vis stops a run beyond 2 % of the energy it can set in motion;
    // a run that does what the physics says stays well inside that: 0.5 % here.
    const auto& check = report["energy_check"];
    ASSERT_GE(energies.size(), 2u);
    const double allowed = check["baseline_total"].get<double>() + check["baseline_elastic"].get<double>() +
                           0.005 * check["energy_scale"].get<double>();
    double highest = energies[1][3];
    for (std::size_t n = 1; n < energies.size(); ++n) highest = std::max(highest, energies[n][3]);
    EXPECT_LE(highest, allowed) << GetParam().name << ": energy grew";
    // The adaptive step respected its bound.
    EXPECT_LE(report["time_step_limits"]["acoustic"]["largest_dt_over_limit"].get<double>(),
              report["time_step_limits"]["acoustic"]["coefficient"].get<double>() * (1 + 1e-12));
}

TEST_P(Scenes, FixedStepCompletesOrStopsWithADiagnosis) {
    const fs::path out = dir_ / "fixed";
    const Result result = run(SPH_VIS_EXECUTABLE, {"--case", GetParam().name, "--dt", "1e-4", "--output", out.string(),
                                                   "--quiet", "--outputs", "energy", "positions"});
    const auto report = check_outputs(out);
    if (GetParam().fixed_dt_completes) {
        EXPECT_EQ(result.exit_code, 0) << result.err;
        EXPECT_EQ(report["outcome"], "completed");
        return;
    }
    ASSERT_EQ(result.exit_code, 4) << result.err;
    EXPECT_EQ(report["outcome"], "unstable");
    // One line: where, which particle and quantity, the bound broken and a stable dt (after, at
    // most, the warning that dt exceeds a bound).
    EXPECT_LE(std::count(result.err.begin(), result.err.end(), '\n'), 2) << result.err;
    EXPECT_EQ(result.err.find("unstable at step"), result.err.rfind("unstable at step")) << result.err;
    for (const char* part : {"unstable at step", "particle", "bound", "a stable dt is <=", "last good state"}) {
        EXPECT_NE(result.err.find(part), std::string::npos) << "missing '" << part << "' in: " << result.err;
    }
    EXPECT_TRUE(report.contains("instability"));
    if (SPH_BUILT_WITH_VTK) {
        EXPECT_TRUE(fs::is_regular_file(out / "last_good_state.vtp"));
    }
}

INSTANTIATE_TEST_SUITE_P(StiffAndExtreme, Scenes,
                         ::testing::Values(SceneCase{"stiff/stiff-fluid", true},
                                           SceneCase{"stiff/very-stiff-fluid", true},
                                           SceneCase{"stiff/viscous-fluid", true},
                                           SceneCase{"stiff/syrup", false},
                                           SceneCase{"extreme/droplet-impact", true},
                                           SceneCase{"extreme/corner-drop", true},
                                           SceneCase{"extreme/coincident-particles", true},
                                           SceneCase{"extreme/wall-and-corner", true},
                                           SceneCase{"extreme/refined-dam-break", true},
                                           SceneCase{"extreme/lone-particle", true}),
                         [](const auto& info) {
                             std::string name = fs::path(info.param.name).filename().string();
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

}  // namespace
