#pragma once
// Wall time per named stage of the step, reported as a table at the end of a run.

#include <chrono>
#include <string>
#include <vector>

namespace sph {

class StageTimers {
public:
    /// Registers a stage; returns the index to time it with. Stages print in registration order.
    int add(const std::string& name);

    class Scope {
    public:
        Scope(StageTimers& timers, int stage) : timers_(timers), stage_(stage), start_(Clock::now()) {}
        ~Scope() { timers_.seconds_[stage_] += std::chrono::duration<double>(Clock::now() - start_).count(); }
        Scope(const Scope&) = delete;
        Scope& operator=(const Scope&) = delete;

    private:
        StageTimers& timers_;
        int stage_;
        std::chrono::steady_clock::time_point start_;
    };

    Scope time(int stage) { return Scope(*this, stage); }

    const std::vector<std::string>& names() const { return names_; }
    const std::vector<double>& seconds() const { return seconds_; }

private:
    using Clock = std::chrono::steady_clock;
    std::vector<std::string> names_;
    std::vector<double> seconds_;
};

}  // namespace sph
