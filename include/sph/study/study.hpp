#pragma once
// What the studies share (sph-study's stability map and error-against-run-time study, and the
// accuracy tests): running a scene in this process, convergence orders, tables (CSV, markdown)
// and the generated part of a docs page.

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sph/data/scene.hpp"
#include "sph/run/simulation.hpp"

namespace sph::study {

/// A scene as `sph-vis` would read it: a case name or file and key overrides ("--dt", "1e-4", ...).
Scene load_scene(const std::string& case_name, const std::vector<std::string>& overrides);

struct RunResult {
    bool stable = false;        ///< reached T with finite values and no energy growth
    std::string failure;        ///< why not, when not
    long steps = 0;
    double wall_seconds = 0.0;  ///< the solver's time, hooks excluded
    Particles final_state;      ///< id order
    StepRecord record;
    ErrorProxies proxies;
    /// Largest growth of E_k + E_p above the blow-up test's baseline (its value after step 1 plus
    /// the elastic energy then), over Simulation::energy_scale(): the test stops a run beyond 0.02.
    double max_energy_growth = 0.0;
};

/// Called at every output time (and the start) with the running simulation.
using SampleHook = std::function<void(const Simulation&)>;

/// Runs `scene` on one rank to T or to the step that went unstable (see Simulation::step).
RunResult run_scene(const Scene& scene, const SampleHook& at_sample = {});

/// Root-mean-square distance between the same ids of two states [m].
double rms_distance(const Particles& a, const Particles& b);

/// One particle's free fall from y0 = 0.5 to t = T (before its bounce at about 0.316 s): the largest
/// |y_n - (y0 - g dt^2 n^2 / 2)| over the steps [m]. Leap-frog with its half first kick is exact
/// for a constant acceleration, so this is round-off.
double free_fall_deviation(const std::string& scheme, double T = 0.3);

/// The consistent model's energy without any dissipation: a drop with 20 % noise in free space with
/// the pressure force alone (mu = alpha = 0, no walls, no gravity, c0 = 20 m/s, to T = 0.02 s), in
/// summation density, whose uneven start stores elastic energy (continuity density starts every
/// particle at rho0, at rest; its step conserves the same energy, with constant offsets). E_k +
/// the stored elastic energy, which the semi-discrete model conserves exactly, at every whole step.
struct InviscidEnergy {
    double largest_error = NAN;  ///< the largest |E - E(0)| [J per m of depth]; NAN when unstable
    double initial = NAN;        ///< E(0) [J per m of depth]
    RunResult result;
};
InviscidEnergy inviscid_energy_error(double dt);

/// Least-squares slope of log(error) against log(step): the observed order of convergence.
double observed_order(const std::vector<double>& steps, const std::vector<double>& errors);

using Row = std::vector<std::string>;
void write_csv(const std::filesystem::path& file, const Row& header, const std::vector<Row>& rows);
std::string markdown_table(const Row& header, const std::vector<Row>& rows);
/// `value` with `digits` significant digits.
std::string number(double value, int digits = 4);

/// Replaces what lies between "<!-- generated: NAME -->" and "<!-- end: NAME -->" in `page`
/// (creating the page or appending the markers when absent), leaving the hand-written rest alone.
void replace_generated(const std::filesystem::path& page, const std::string& name, const std::string& content);

/// Build type and processor, for the note under a generated table.
std::string machine_note();

}  // namespace sph::study
