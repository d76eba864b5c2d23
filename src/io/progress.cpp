#include "sph/io/progress.hpp"

#include <cstdio>

namespace sph {

namespace {
double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}
}  // namespace

void Progress::start(const Simulation&) {
    started_ = last_line_ = Clock::now();
}

void Progress::after_step(const Simulation& simulation) {
    // Reading the clock is cheap, but not free on every step of a small scene.
    if (!live_line_ || simulation.comm().rank() != 0 || simulation.steps_done() % 16 != 0) return;
    const auto now = Clock::now();
    if (seconds_between(last_line_, now) < 0.25) return;
    last_line_ = now;
    const double elapsed = seconds_between(started_, now);
    const double done = static_cast<double>(simulation.steps_done());
    // In adaptive mode the number of steps is not known ahead: estimate from simulated time.
    const double fraction = simulation.time() / simulation.params().T;
    const double remaining = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\rstep %ld  t = %.4g of %.4g s  dt = %.3g s  elapsed %.1f s  remaining %.1f s  %.3g particle-steps/s ",
                 simulation.steps_done(), simulation.time(), simulation.params().T, simulation.last_dt(), elapsed,
                 remaining, done * static_cast<double>(simulation.global_count()) / elapsed);
}

void Progress::finish(const Simulation& simulation) {
    const ErrorProxies proxies = simulation.error_proxies();  // collective
    if (simulation.comm().rank() != 0) return;
    const double elapsed = seconds_between(started_, Clock::now());
    if (live_line_) std::fprintf(stderr, "\r\033[K");
    const double particle_steps = static_cast<double>(simulation.global_count()) * simulation.steps_done();
    std::fprintf(stderr,
                 "%s: %zu particles, %ld steps to t = %g s in %.2f s (%.3g particle-steps/s) on %d rank%s -> %s\n",
                 simulation.scene().name.c_str(), simulation.global_count(), simulation.steps_done(), simulation.time(),
                 elapsed, elapsed > 0 ? particle_steps / elapsed : 0.0, simulation.comm().size(),
                 simulation.comm().size() == 1 ? "" : "s", output_dir_.c_str());
    const StepRecord& record = simulation.step_record();
    std::fprintf(stderr,
                 "  accuracy: |rho - rho0| / rho0 max %.3g mean %.3g; dt / limit max: acoustic %.3g viscous %.3g "
                 "force %.3g; walls took %.3g J/m%s\n",
                 proxies.max_density_deviation, proxies.mean_density_deviation, record.largest_number(0),
                 record.largest_number(1), record.largest_number(2), proxies.wall_energy_removed,
                 simulation.went_unstable() ? "; STOPPED: the run went unstable" : "");
}

void LimitWarning::after_step(const Simulation& simulation) {
    if (said_ || simulation.first_excess().step < 0) return;
    said_ = true;
    if (simulation.comm().rank() == 0) std::fprintf(stderr, "sph-vis: %s\n", simulation.first_excess().message().c_str());
}

}  // namespace sph
