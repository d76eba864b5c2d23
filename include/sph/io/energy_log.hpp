#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "sph/run/observer.hpp"

namespace sph {

/// energy.txt (model.md, "Energies"): `t Ek Ep Et` at t = 0 and at every output time, 17 digits.
class EnergyLog final : public Observer {
public:
    explicit EnergyLog(std::filesystem::path file);
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;

private:
    void flush();

    std::filesystem::path path_;
    std::ofstream file_;
    std::string pending_;  // lines not yet written: one write per ~64 KiB or second, not per step
    std::chrono::steady_clock::time_point flushed_ = std::chrono::steady_clock::now();
};

}  // namespace sph
