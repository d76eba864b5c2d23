#include "sph/io/exclusion_log.hpp"

#include <cerrno>

#include "sph/io/byte_codec.hpp"
#include "sph/io/files.hpp"
#include "sph/io/number_format.hpp"

namespace sph {

void ExclusionLog::observe(const RunView& run) {
    if (run.clock().steps == 0) {  // the start: a fresh file, empty until a particle leaves
        if (run.writes_files()) open(std::ios::trunc);
        return;
    }
    if (run.excluded_by_last_step() == 0) return;  // the same on every rank: no gather
    const Particles gone = run.gather_excluded();  // collective
    if (!run.writes_files()) return;
    std::string lines;
    for (std::size_t k = 0; k < gone.size(); ++k) {
        lines += std::to_string(run.clock().steps);
        lines += ' ';
        append_number(lines, run.clock().time);
        lines += ' ';
        lines += std::to_string(gone.id[k]);
        for (const double value : {gone.x[k], gone.y[k], gone.vx[k], gone.vy[k]}) {
            lines += ' ';
            append_number(lines, value);
        }
        lines += '\n';
    }
    // Exclusions are rare events: each step's lines reach the disk at once.
    errno = 0;
    file_.write(lines.data(), static_cast<std::streamsize>(lines.size()));
    file_.flush();
    if (!file_) throw write_failure(path_);
    written_ += lines.size();
}

void ExclusionLog::finish(const RunView& run) {
    if (!run.writes_files() || !file_.is_open()) return;
    file_.close();
    if (!file_) throw write_failure(path_);
}

std::string ExclusionLog::checkpoint(const RunView& run) {
    if (!run.writes_files()) return {};
    ByteWriter state;
    state.u64(written_);
    return state.take();
}

void ExclusionLog::resume(const RunView& run, const std::string& saved) {
    if (!run.writes_files()) return;
    if (saved.empty()) {
        open(std::ios::trunc);
        return;
    }
    ByteReader state(saved);
    written_ = state.u64();
    std::error_code error;
    const auto size = std::filesystem::file_size(path_, error);
    if (error || size < written_) {
        throw std::runtime_error(path_.string() + ": shorter than when the checkpoint was written; cannot continue it");
    }
    std::filesystem::resize_file(path_, written_);
    open(std::ios::app);
}

void ExclusionLog::open(std::ios::openmode mode) {
    file_.open(path_, std::ios::out | mode);
    if (!file_) throw std::runtime_error(path_.string() + ": cannot be written");
    if (mode & std::ios::trunc) written_ = 0;
}

}  // namespace sph
