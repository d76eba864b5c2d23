#pragma once

#include <chrono>
#include <string>

#include "sph/run/observer.hpp"

namespace sph {

/// The progress line on stderr (only when stderr is a terminal) and the summary at the end: what
/// the run cost and the proxies of its accuracy. The run's clock starts at construction.
class Progress final : public Observer {
public:
    Progress(bool live_line, std::string output_dir);
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;

private:
    using Clock = std::chrono::steady_clock;
    bool live_line_;
    std::string output_dir_;
    Clock::time_point started_, last_line_;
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
