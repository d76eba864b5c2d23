#pragma once

#include <chrono>
#include <filesystem>

#include "sph/run/observer.hpp"
#include "sph/io/visual_outputs.hpp"

namespace sph {

/// run.json: the resolved parameters, the size and cost of the run and the time of every stage.
class RunReport final : public Observer {
public:
    RunReport(std::filesystem::path file, const VisualOutputs& visuals) : path_(std::move(file)), visuals_(visuals) {}
    void start(const Simulation& simulation) override;
    void finish(const Simulation& simulation) override;

private:
    std::filesystem::path path_;
    const VisualOutputs& visuals_;
    std::chrono::steady_clock::time_point started_;
};

}  // namespace sph
