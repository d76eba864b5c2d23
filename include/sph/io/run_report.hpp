#pragma once

#include <chrono>
#include <filesystem>

#include "sph/io/visual_outputs.hpp"
#include "sph/run/observer.hpp"

namespace sph {

/// run.json: the resolved parameters, the size and cost of the run and the time of every stage.
/// Written at the start with "outcome": "running", again at every checkpoint and at the end. The
/// run's wall time counts from this observer's construction, just before the first step.
class RunReport final : public Observer {
public:
    /// `restarted_from`: the checkpoint file the run continues from; empty for a fresh start.
    RunReport(std::filesystem::path file, const VisualOutputs& visuals, std::filesystem::path restarted_from = {})
        : Observer({.at_start = true}),
          path_(std::move(file)),
          visuals_(visuals),
          restarted_from_(std::move(restarted_from)),
          started_(std::chrono::steady_clock::now()) {}
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;
    std::string checkpoint(const RunView& run) override;
    void resume(const RunView& run, const std::string& saved) override;

private:
    void write(const RunView& run, const char* outcome);  // collective
    std::filesystem::path path_;
    const VisualOutputs& visuals_;
    std::filesystem::path restarted_from_;
    long restart_steps_ = 0;
    double restart_time_ = 0.0;
    std::chrono::steady_clock::time_point started_;
};

}  // namespace sph
