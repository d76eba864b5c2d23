#pragma once

#include <chrono>
#include <filesystem>

#include "sph/io/visual_outputs.hpp"
#include "sph/run/observer.hpp"

namespace sph {

/// run.json: the resolved parameters, the size and cost of the run and the time of every stage.
/// Written at the start with "outcome": "running" and again at the end. The run's wall time
/// counts from this observer's construction, just before the first step.
class RunReport final : public Observer {
public:
    RunReport(std::filesystem::path file, const VisualOutputs& visuals)
        : Observer({.at_start = true}),
          path_(std::move(file)),
          visuals_(visuals),
          started_(std::chrono::steady_clock::now()) {}
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;

private:
    void write(const RunView& run, const char* outcome);  // collective
    std::filesystem::path path_;
    const VisualOutputs& visuals_;
    std::chrono::steady_clock::time_point started_;
};

}  // namespace sph
