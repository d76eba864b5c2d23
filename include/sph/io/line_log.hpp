#pragma once
// Tables written a line per observed state: energy.txt and diagnostics.csv. Lines are kept in
// memory and written whole, once per ~64 KiB or second rather than per step; a checkpoint flushes
// and keeps the file's length, which a restart cuts the file back to before it goes on.

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "sph/io/line_file.hpp"
#include "sph/run/observer.hpp"

namespace sph {

class LineLog final : public Observer {
public:
    /// Appends the line of a state, '\n' included. Called on every rank, so that it may make
    /// collective calls; only the line of the rank that writes files is kept.
    using Row = std::function<void(const RunView&, std::string& lines)>;

    /// `header` (if not empty) is the file's first line; `name` is what checkpoints call it.
    LineLog(std::filesystem::path file, Trigger trigger, std::string name, std::string header, Row row);
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;
    std::string_view name() const override { return name_; }
    std::string checkpoint(const RunView& run) override;
    void resume(const RunView& run, const std::string& saved) override;

private:
    void flush();

    LineFile file_;
    std::string name_, header_;
    Row row_;
    std::string pending_;
    std::chrono::steady_clock::time_point flushed_ = std::chrono::steady_clock::now();
};

/// energy.txt (model.md, "Energies"): `t Ek Ep Et` at t = 0 and at every output time, each number
/// in its shortest exact form.
std::unique_ptr<LineLog> energy_log(std::filesystem::path file);

/// diagnostics.csv: its header at the start, then at every output time after t = 0 the step that led there (dt and the three
/// limits it was chosen against), its largest |rho - rho0| / rho0, the largest speed after it and
/// the kinetic energy the walls have taken so far, with a header; numbers in their shortest exact
/// form.
std::unique_ptr<LineLog> diagnostics_log(std::filesystem::path file);

}  // namespace sph
