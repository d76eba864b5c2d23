#include "sph/progress.hpp"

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
    const double remaining = elapsed * (simulation.total_steps() - done) / done;
    std::fprintf(stderr, "\rstep %ld/%ld  t = %.4g of %.4g s  elapsed %.1f s  remaining %.1f s  %.3g particle-steps/s ",
                 simulation.steps_done(), simulation.total_steps(), simulation.time(), simulation.params().T, elapsed,
                 remaining, done * static_cast<double>(simulation.global_count()) / elapsed);
}

void Progress::finish(const Simulation& simulation) {
    if (simulation.comm().rank() != 0) return;
    const double elapsed = seconds_between(started_, Clock::now());
    if (live_line_) std::fprintf(stderr, "\r\033[K");
    const double particle_steps = static_cast<double>(simulation.global_count()) * simulation.steps_done();
    std::fprintf(stderr,
                 "%s: %zu particles, %ld steps to t = %g s in %.2f s (%.3g particle-steps/s) on %d rank%s -> %s\n",
                 simulation.scene().name.c_str(), simulation.global_count(), simulation.steps_done(), simulation.time(),
                 elapsed, elapsed > 0 ? particle_steps / elapsed : 0.0, simulation.comm().size(),
                 simulation.comm().size() == 1 ? "" : "s", output_dir_.c_str());
}

}  // namespace sph
