#include "sph/io/energy_log.hpp"

#include <stdexcept>

#include "sph/io/number_format.hpp"

namespace sph {

EnergyLog::EnergyLog(std::filesystem::path file)
    : Observer({.at_start = true, .every_output = 1}), path_(std::move(file)) {}

void EnergyLog::observe(const RunView& run) {
    if (!run.writes_files()) return;
    if (!file_.is_open()) {
        file_.open(path_, std::ios::out | std::ios::trunc);
        if (!file_) throw std::runtime_error(path_.string() + ": cannot be written");
    }
    const Energies& e = run.energies();
    append_number(pending_, run.clock().time);
    for (const double value : {e.kinetic, e.potential, e.total}) {
        pending_ += ' ';
        append_number(pending_, value);
    }
    pending_ += '\n';
    // Whole lines reach the disk at least once a second, so a killed run leaves its energies up
    // to then; between, one write per ~64 KiB.
    const auto now = std::chrono::steady_clock::now();
    if (pending_.size() > (1u << 16) || now - flushed_ > std::chrono::seconds(1)) {
        flush();
        flushed_ = now;
    }
}

void EnergyLog::finish(const RunView& run) {
    if (!run.writes_files() || !file_.is_open()) return;
    flush();
    file_.close();
    if (!file_) throw std::runtime_error(path_.string() + ": write failed");
}

void EnergyLog::flush() {
    file_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    file_.flush();
    if (!file_) throw std::runtime_error(path_.string() + ": write failed");
    pending_.clear();
}

}  // namespace sph
