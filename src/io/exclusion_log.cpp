#include "sph/io/exclusion_log.hpp"

#include "sph/io/number_format.hpp"

namespace sph {

void ExclusionLog::observe(const RunView& run) {
    if (run.clock().steps == 0) {  // the start: a fresh file, empty until a particle leaves
        if (run.writes_files()) file_.start();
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
    file_.append(lines);  // exclusions are rare events: each step's lines reach the disk at once
}

void ExclusionLog::finish(const RunView& run) {
    if (run.writes_files() && file_.is_open()) file_.close();
}

std::string ExclusionLog::checkpoint(const RunView& run) {
    return run.writes_files() ? file_.saved() : std::string();
}

void ExclusionLog::resume(const RunView& run, const std::string& saved) {
    if (run.writes_files()) file_.resume(saved);
}

}  // namespace sph
