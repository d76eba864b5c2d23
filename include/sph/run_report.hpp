#pragma once

#include <chrono>
#include <filesystem>

#include "sph/observer.hpp"

namespace sph {

/// run.json: the resolved parameters, the size and cost of the run and the time of every stage.
class RunReport final : public Observer {
public:
    explicit RunReport(std::filesystem::path file) : path_(std::move(file)) {}
    void start(const Simulation& simulation) override;
    void finish(const Simulation& simulation) override;

private:
    std::filesystem::path path_;
    std::chrono::steady_clock::time_point started_;
};

}  // namespace sph
