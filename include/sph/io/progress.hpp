#pragma once

#include <chrono>
#include <string>

#include "sph/run/observer.hpp"

namespace sph {

/// Ends the progress line on the terminal, if one is showing, so that a message written next
/// starts a line of its own. Every message written while a run goes calls it first.
void end_progress_line();

/// Progress on stderr and the summary at the end: what the run cost and the proxies of its
/// accuracy. On a terminal a line rewritten in place four times a second, cut to the terminal's
/// width; elsewhere (a batch job, mpirun, a file) a line of its own every `plain_every` seconds.
/// The run's clock starts at construction.
class Progress final : public Observer {
public:
    Progress(bool live_line, double plain_every, std::string output_dir);
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;
    void resume(const RunView& run, const std::string&) override { steps_before_ = run.clock().steps; }

private:
    using Clock = std::chrono::steady_clock;
    long steps_before_ = 0;  // of a restarted run, taken before this process started
    bool live_line_;
    double plain_every_;
    std::string output_dir_;
    Clock::time_point started_, last_line_;
};

/// Says once, on stderr (even with --quiet), when at its speed over the first seconds the run
/// would need more than a day: a user who asked for that by mistake learns it at once.
class LongRunNote final : public Observer {
public:
    LongRunNote() : Observer({.every_step = 64}) {}
    void observe(const RunView& run) override;
    void resume(const RunView& run, const std::string&) override { time_before_ = run.clock().time; }

private:
    std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
    double time_before_ = 0.0;
    bool said_ = false;
};

/// Fixed mode: says once, on stderr, when dt first exceeds a stability bound (even with --quiet).
class LimitWarning final : public Observer {
public:
    LimitWarning() : Observer({.every_step = 1}) {}
    void observe(const RunView& run) override;

private:
    bool said_ = false;
};

}  // namespace sph
