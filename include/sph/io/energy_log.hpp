#pragma once

#include <chrono>
#include <filesystem>
#include <string>

#include "sph/io/line_file.hpp"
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

    LineFile file_;
    std::string pending_;  // lines not yet written: one write per ~64 KiB or second, not per step
    std::chrono::steady_clock::time_point flushed_ = std::chrono::steady_clock::now();
};

}  // namespace sph
