#include "sph/io/energy_log.hpp"

#include <cerrno>
#include <stdexcept>

#include "sph/io/byte_codec.hpp"
#include "sph/io/files.hpp"
#include "sph/io/number_format.hpp"

namespace sph {

EnergyLog::EnergyLog(std::filesystem::path file)
    : Observer({.at_start = true, .every_output = 1}), path_(std::move(file)) {}

void EnergyLog::observe(const RunView& run) {
    if (!run.writes_files() || failed_) return;  // after a failed write, the run is about to stop
    if (!file_.is_open()) open(std::ios::trunc);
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
    if (!file_) throw write_failure(path_);
}

std::string EnergyLog::checkpoint(const RunView& run) {
    if (!run.writes_files() || failed_) return {};
    flush();
    flushed_ = std::chrono::steady_clock::now();
    ByteWriter state;
    state.u64(written_);
    return state.take();
}

void EnergyLog::resume(const RunView& run, const std::string& saved) {
    if (!run.writes_files()) return;
    if (saved.empty()) {  // the run that wrote the checkpoint kept no energies: from here on
        open(std::ios::trunc);
        return;
    }
    // The lines after the checkpoint's state (of a run stopped later than it) are dropped: the
    // restart writes them again.
    ByteReader state(saved);
    written_ = state.u64();
    std::error_code error;
    const auto size = std::filesystem::file_size(path_, error);
    if (error || size < written_) {
        throw std::runtime_error(path_.string() + ": shorter than when the checkpoint was written (" +
                                 std::to_string(written_) + " bytes); cannot continue it");
    }
    std::filesystem::resize_file(path_, written_);
    open(std::ios::app);
}

void EnergyLog::open(std::ios::openmode mode) {
    file_.open(path_, std::ios::out | mode);
    if (!file_) throw std::runtime_error(path_.string() + ": cannot be written");
    if (mode & std::ios::trunc) written_ = 0;
}

void EnergyLog::flush() {
    errno = 0;
    file_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    file_.flush();
    if (!file_) {
        // Part of the batch may have reached the disk (a full one takes what fits): cut back to
        // the last whole line, so that the file holds whole lines only.
        const auto failure = write_failure(path_);
        file_.close();
        failed_ = true;
        std::error_code ignored;
        std::filesystem::resize_file(path_, written_, ignored);
        throw failure;
    }
    written_ += pending_.size();
    pending_.clear();
}

}  // namespace sph
