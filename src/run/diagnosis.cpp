#include "sph/run/diagnosis.hpp"

#include <cmath>
#include <cstdio>

#include "sph/model/time_step.hpp"
#include "sph/parallel/records.hpp"

namespace sph {
namespace {

// The particle a diagnosis names, and what is wrong with it.
struct Culprit {
    double value;  ///< the offending value; for non-finite fields, minus the id (lowest id wins)
    std::int64_t id;
    int field;  ///< 0 position, 1 velocity, 2 density, 3 acceleration
};

constexpr const char* field_names[] = {"position", "velocity", "density", "acceleration"};

Culprit culprit_of(Problem problem, const Particles& p, std::size_t i) {
    switch (problem) {
        case Problem::non_finite: {
            Culprit c{-no_limit, p.id[i], 0};
            const bool bad[] = {!std::isfinite(p.x[i] + p.y[i]), !std::isfinite(p.vx[i] + p.vy[i]),
                                !std::isfinite(p.rho[i]), !std::isfinite(p.ax[i] + p.ay[i])};
            for (int f = 3; f >= 0; --f) {
                if (bad[f]) c = {-static_cast<double>(p.id[i]), p.id[i], f};
            }
            return c;
        }
        case Problem::density:
            return {p.rho[i], p.id[i], 2};
        case Problem::speed:
        case Problem::energy:
            return {std::hypot(p.vx[i], p.vy[i]), p.id[i], 1};
        case Problem::step_collapse:
            break;
    }
    return {std::hypot(p.ax[i], p.ay[i]), p.id[i], 3};
}

// The worst particle over all ranks, on rank 0.
Culprit worst_culprit(Problem problem, const Particles& p, const std::vector<std::uint8_t>& owned, Comm& comm) {
    Culprit worst{-no_limit, -1, 0};
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!owned[i]) continue;
        const Culprit c = culprit_of(problem, p, i);
        if (c.value > worst.value) worst = c;
    }
    for (const auto& from : gather_records<Culprit>(comm, {&worst, 1})) {
        if (!from.empty() && from.front().value > worst.value) worst = from.front();
    }
    return worst;
}

std::string what_went_wrong(Problem problem, const Culprit& worst, const FailedState& state) {
    const Stepping& stepping = state.scene.stepping;
    const auto id = static_cast<long long>(worst.id);
    char what[400];
    switch (problem) {
        case Problem::non_finite:
            if (worst.id < 0) {
                std::snprintf(what, sizeof what, "the energies are not finite (too large to sum)");
            } else {
                std::snprintf(what, sizeof what, "particle %lld has a non-finite %s", id, field_names[worst.field]);
            }
            break;
        case Problem::speed:
            std::snprintf(what, sizeof what, "particle %lld moves at %.3g m/s, beyond %g x the reference speed %.3g m/s",
                          id, worst.value, stepping.blow_up_speed, reference_speed(state.scene));
            break;
        case Problem::energy:
            std::snprintf(what, sizeof what,
                          "E_k + E_p rose to %.4g J/m, above its value after step 1, %.4g J/m, by more than the "
                          "elastic energy then, %.3g J/m, and %g %% of the energy scale %.3g J/m (fastest: particle "
                          "%lld at %.3g m/s)",
                          state.energies.total, state.baseline.total, state.baseline.elastic,
                          100 * stepping.blow_up_energy, state.energy_scale, id, worst.value);
            break;
        case Problem::density:
            std::snprintf(what, sizeof what, "particle %lld is packed to %.4g kg/m^3, beyond %g x rho0 = %.4g kg/m^3", id,
                          worst.value, stepping.blow_up_density, stepping.blow_up_density * state.scene.params.rho0);
            break;
        case Problem::step_collapse:
            std::snprintf(what, sizeof what,
                          "particle %lld accelerates at %.3g m/s^2: the stable step fell below a millionth of dt", id,
                          worst.value);
            break;
    }
    return what;
}

// Which bound the step that led here broke, judged at the last good state.
std::string which_bound(const FailedState& state) {
    const StepLimits& limits = state.last_good.kept ? state.last_good.limits : state.limits;
    const double dt = state.clock.dt;
    const StabilityCoefficients& coefficients = stability_coefficients_of(state.scene.model);
    int broken = 0;
    double worst_ratio = 0.0;
    for (int which = 0; which < limit_count; ++which) {
        const double ratio = dt / (coefficients.of(which) * limit_of(limits, which));
        if (ratio > worst_ratio) {
            worst_ratio = ratio;
            broken = which;
        }
    }
    char why[400];
    std::snprintf(why, sizeof why, "dt = %.3g s was %.3g x the %s bound (%g x the %s limit %.3g s)%s; a stable dt is <= %.3g s",
                  dt, worst_ratio, limit_names[broken], coefficients.of(broken), limit_names[broken],
                  limit_of(limits, broken), worst_ratio > 1.0 ? "" : ", within it", stable_step(limits, coefficients));
    return why;
}

}  // namespace

std::string diagnose(Problem problem, const Particles& particles, const std::vector<std::uint8_t>& owned,
                     const FailedState& state, Comm& comm) {
    const Culprit worst = worst_culprit(problem, particles, owned, comm);
    if (comm.rank() != 0) return "";
    const Snapshot& good = state.last_good;
    const StepClock& kept = good.stepping.clock;
    char where[200];
    const long failed_step = good.kept ? kept.steps + 1 : state.clock.steps;
    std::snprintf(where, sizeof where, "unstable at step %ld (t = %.6g s): ", failed_step, state.clock.time);
    char stopped[200];
    if (good.kept) {
        std::snprintf(stopped, sizeof stopped, "; stopped with the last good state, step %ld (t = %.6g s)", kept.steps,
                      kept.time);
    } else {
        std::snprintf(stopped, sizeof stopped, "; stopped with the initial state, which did not pass");
    }
    return std::string(where) + what_went_wrong(problem, worst, state) + "; " + which_bound(state) + stopped;
}

std::string describe_initial_problem(Problem problem, const Particles& particles, const std::vector<std::uint8_t>& owned,
                                     const FailedState& state, Comm& comm) {
    const Culprit worst = worst_culprit(problem, particles, owned, comm);
    if (comm.rank() != 0) return "";
    return "the initial state cannot be run: " + what_went_wrong(problem, worst, state);
}

}  // namespace sph
