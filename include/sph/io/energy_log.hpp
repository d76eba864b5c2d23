#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "sph/run/observer.hpp"

namespace sph {

/// energy.txt (model.md, "Energies"): `t Ek Ep Et` at t = 0 and after every step, 17 digits.
class EnergyLog final : public Observer {
public:
    explicit EnergyLog(std::filesystem::path file);
    void start(const Simulation& simulation) override;
    void after_step(const Simulation& simulation) override;
    void finish(const Simulation& simulation) override;

private:
    void append(const Simulation& simulation);
    void flush();

    std::filesystem::path path_;
    std::ofstream file_;
    std::string pending_;  // lines not yet written: one write per ~64 KiB instead of one per step
};

}  // namespace sph
