#include "sph/io/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <string>

namespace sph {

namespace {

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

// Whether the terminal's last line is a progress line, which a message must end first. Written
// on the solver's thread, read by whoever writes a message (an output thread too).
std::atomic<bool> progress_line_showing{false};

// Columns of the terminal on stderr; 80 when it does not say.
std::size_t terminal_width() {
    winsize size{};
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
    return 80;
}

}  // namespace

void end_progress_line() {
    // Back to the line's start and cleared to its end: the message then writes over it.
    if (progress_line_showing.exchange(false)) std::fputs("\r\033[K", stderr);
}

void LongRunNote::observe(const RunView& run) {
    if (!run.writes_files() || said_) return;
    const double elapsed = seconds_between(started_, std::chrono::steady_clock::now());
    const double simulated = run.clock().time - time_before_;
    if (elapsed < 2.0 || simulated <= 0) return;
    const double remaining = elapsed * (run.params().T - run.clock().time) / simulated;
    said_ = true;
    if (remaining < 86400) return;
    end_progress_line();
    std::fprintf(stderr, "sph-vis: note: at its speed so far (t = %.4g s of T = %.4g s in %.0f s) this run needs about "
                 "%.3g more days\n", run.clock().time, run.params().T, elapsed, remaining / 86400);
}

// Reading the clock is cheap, but not free on every step of a small scene: a look every 16 steps.
Progress::Progress(bool live_line, double plain_every, std::string output_dir)
    : Observer({.every_step = 16}),
      live_line_(live_line),
      plain_every_(plain_every),
      output_dir_(std::move(output_dir)),
      started_(Clock::now()),
      last_line_(started_) {}

void Progress::observe(const RunView& run) {
    if (!run.writes_files()) return;
    const auto now = Clock::now();
    if (seconds_between(last_line_, now) < (live_line_ ? 0.25 : plain_every_)) return;
    last_line_ = now;
    const double elapsed = seconds_between(started_, now);
    const StepClock& clock = run.clock();
    const double done = static_cast<double>(clock.steps);
    // In adaptive mode the number of steps is not known ahead: estimate from simulated time.
    const double fraction = clock.time / run.params().T;
    const double remaining = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    char line[256];
    std::snprintf(line, sizeof line, "step %ld  t = %.4g of %.4g s  dt = %.3g s  elapsed %.1f s  remaining %.1f s  %.3g particle-steps/s",
                  clock.steps, clock.time, run.params().T, clock.dt, elapsed, remaining,
                  done * static_cast<double>(run.particle_count()) / elapsed);
    if (!live_line_) {
        std::fprintf(stderr, "%s\n", line);
        return;
    }
    // One column short of the width: a line that filled it would wrap on some terminals.
    std::string shown(line);
    if (const std::size_t width = terminal_width(); shown.size() >= width) shown.resize(width - 1);
    std::fprintf(stderr, "\r%s\033[K", shown.c_str());
    progress_line_showing.store(true);
}

void Progress::finish(const RunView& run) {
    const ErrorProxies proxies = run.error_proxies();  // collective
    if (!run.writes_files()) return;
    const double elapsed = seconds_between(started_, Clock::now());
    end_progress_line();
    const double particle_steps = static_cast<double>(run.particle_count()) * (run.clock().steps - steps_before_);
    std::fprintf(stderr,
                 "%s: %zu particles, %ld steps to t = %g s in %.2f s (%.3g particle-steps/s) on %d rank%s -> %s\n",
                 run.scene().name.c_str(), run.particle_count(), run.clock().steps, run.clock().time, elapsed,
                 elapsed > 0 ? particle_steps / elapsed : 0.0, run.ranks(), run.ranks() == 1 ? "" : "s",
                 output_dir_.c_str());
    const StepRecord& record = run.step_record();
    std::string numbers;
    for (int which = 0; which < limit_count; ++which) {
        char number[64];
        std::snprintf(number, sizeof number, " %s %.3g", limit_names[which], record.largest_number(which));
        numbers += number;
    }
    std::fprintf(stderr, "  accuracy: |rho - rho0| / rho0 max %.3g mean %.3g; dt / limit max:%s; walls took %.3g J/m%s\n",
                 proxies.max_density_deviation, proxies.mean_density_deviation, numbers.c_str(),
                 proxies.wall_energy_removed,
                 run.went_unstable()        ? "; STOPPED: the run went unstable"
                 : !run.failure().empty()   ? "; STOPPED: an output failed"
                 : run.interrupted()        ? "; STOPPED by a signal"
                                            : "");
}

void LimitWarning::observe(const RunView& run) {
    if (said_ || run.first_excess().step < 0) return;
    said_ = true;
    if (!run.writes_files()) return;
    end_progress_line();
    std::fprintf(stderr, "sph-vis: %s\n", run.first_excess().message(stability_coefficients_of(run.scene().model)).c_str());
}

}  // namespace sph
