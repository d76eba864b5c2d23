#include "sph/io/line_log.hpp"

#include "sph/io/number_format.hpp"
#include "sph/run/run_view.hpp"

namespace sph {

LineLog::LineLog(std::filesystem::path file, Trigger trigger, std::string name, std::string header, Row row)
    : Observer(trigger), file_(std::move(file)), name_(std::move(name)), header_(std::move(header)), row_(std::move(row)) {}

void LineLog::observe(const RunView& run) {
    std::string line;
    row_(run, line);  // first: it may be collective, and every rank makes the same calls
    // After a failed write the run is about to stop.
    if (!run.writes_files() || file_.failed()) return;
    if (!file_.is_open()) {
        file_.start();
        if (!header_.empty()) pending_ += header_ + '\n';
    }
    pending_ += line;
    // Whole lines reach the disk at least once a second, so a killed run leaves its table up to
    // then; between, one write per ~64 KiB.
    const auto now = std::chrono::steady_clock::now();
    if (pending_.size() > (1u << 16) || now - flushed_ > std::chrono::seconds(1)) {
        flush();
        flushed_ = now;
    }
}

void LineLog::finish(const RunView& run) {
    if (!run.writes_files() || !file_.is_open()) return;
    flush();
    file_.close();
}

std::string LineLog::checkpoint(const RunView& run) {
    if (!run.writes_files()) return {};
    if (!file_.failed()) flush();
    flushed_ = std::chrono::steady_clock::now();
    return file_.saved();
}

void LineLog::resume(const RunView& run, const std::string& saved) {
    // The lines after the checkpoint's state (of a run stopped later than it) are dropped: the
    // restart writes them again.
    if (run.writes_files()) file_.resume(saved);
}

void LineLog::flush() {
    file_.append(pending_);
    pending_.clear();
}

std::unique_ptr<LineLog> energy_log(std::filesystem::path file) {
    return std::make_unique<LineLog>(std::move(file), Trigger{.at_start = true, .every_output = 1}, "energy.txt", "",
                                     [](const RunView& run, std::string& line) {
                                         if (!run.writes_files()) return;
                                         const Energies& e = run.energies();
                                         append_number(line, run.clock().time);
                                         for (const double value : {e.kinetic, e.potential, e.total}) {
                                             line += ' ';
                                             append_number(line, value);
                                         }
                                         line += '\n';
                                     });
}

std::unique_ptr<LineLog> diagnostics_log(std::filesystem::path file) {
    return std::make_unique<LineLog>(
        // At the start too, which writes no row but the header: a checkpoint made before the
        // first output time then keeps a file a restart can continue.
        std::move(file), Trigger{.at_start = true, .every_output = 1}, "diagnostics.csv",
        "t,dt,dt_limit_acoustic,dt_limit_viscous,dt_limit_force,max_density_deviation,max_speed,wall_energy_removed",
        [](const RunView& run, std::string& line) {
            if (run.clock().steps == 0) return;  // no step yet: nothing to say of one
            const double wall_energy = run.error_proxies().wall_energy_removed;  // collective
            if (!run.writes_files()) return;
            const LastStep& step = run.last_step();
            bool first = true;
            for (const double value : {run.clock().time, step.dt, step.limits.acoustic, step.limits.viscous,
                                       step.limits.force, step.max_density_deviation, step.max_speed, wall_energy}) {
                if (!first) line += ',';
                first = false;
                line += shortest_number(value);
            }
            line += '\n';
        });
}

}  // namespace sph
