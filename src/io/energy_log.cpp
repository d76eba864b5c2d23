#include "sph/io/energy_log.hpp"

#include <cerrno>
#include <stdexcept>

#include "sph/io/byte_codec.hpp"
#include "sph/io/files.hpp"
#include "sph/io/number_format.hpp"

namespace sph {

EnergyLog::EnergyLog(std::filesystem::path file)
    : Observer({.at_start = true, .every_output = 1}), file_(std::move(file)) {}

void EnergyLog::observe(const RunView& run) {
    if (!run.writes_files() || file_.failed()) return;  // after a failed write, the run is about to stop
    if (!file_.is_open()) file_.start();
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
}

std::string EnergyLog::checkpoint(const RunView& run) {
    if (!run.writes_files()) return {};
    if (!file_.failed()) flush();
    flushed_ = std::chrono::steady_clock::now();
    return file_.saved();
}

void EnergyLog::resume(const RunView& run, const std::string& saved) {
    // The lines after the checkpoint's state (of a run stopped later than it) are dropped: the
    // restart writes them again.
    if (run.writes_files()) file_.resume(saved);
}

void EnergyLog::flush() {
    file_.append(pending_);
    pending_.clear();
}

}  // namespace sph
