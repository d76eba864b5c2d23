#pragma once

#include <chrono>
#include <cstdint>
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
    std::string_view name() const override { return "energy.txt"; }
    /// Flushes; keeps the file's length, which a restart cuts it back to.
    std::string checkpoint(const RunView& run) override;
    void resume(const RunView& run, const std::string& saved) override;

private:
    void flush();
    void open(std::ios::openmode mode);

    std::filesystem::path path_;
    std::ofstream file_;
    std::uint64_t written_ = 0;  // bytes in the file
    bool failed_ = false;
    std::string pending_;  // lines not yet written: one write per ~64 KiB or second, not per step
    std::chrono::steady_clock::time_point flushed_ = std::chrono::steady_clock::now();
};

}  // namespace sph
