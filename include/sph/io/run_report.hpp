#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/io/visual_outputs.hpp"
#include "sph/run/observer.hpp"

namespace sph {

/// What made a run: the program (as --version says it) and the command line, for run.json.
struct Provenance {
    std::string version, commit, build_type;
    std::string rendering;  ///< visual_outputs_build()
    std::string mpi;        ///< mpi_library()
    std::vector<std::string> command_line;  ///< the arguments after the program's name
    std::string host;                       ///< the machine rank 0 runs on
};

/// run.json: the resolved parameters, the size and cost of the run and the time of every stage.
/// Written at the start with "outcome": "running", again at every checkpoint and at the end. The
/// run's wall time counts from this observer's construction, just before the first step.
class RunReport final : public Observer {
public:
    /// `restarted_from`: the checkpoint file the run continues from; empty for a fresh start.
    RunReport(std::filesystem::path file, const VisualOutputs& visuals, Provenance provenance,
              std::filesystem::path restarted_from = {})
        : Observer({.at_start = true}),
          path_(std::move(file)),
          visuals_(visuals),
          provenance_(std::move(provenance)),
          restarted_from_(std::move(restarted_from)),
          started_(std::chrono::steady_clock::now()) {}
    void observe(const RunView& run) override;
    void finish(const RunView& run) override;
    std::string checkpoint(const RunView& run) override;
    void resume(const RunView& run, const std::string& saved) override;

private:
    void write(const RunView& run, const char* outcome);  // collective
    std::filesystem::path path_;
    const VisualOutputs& visuals_;
    Provenance provenance_;
    std::filesystem::path restarted_from_;
    long restart_steps_ = 0;
    double restart_time_ = 0.0;
    std::chrono::steady_clock::time_point started_;
};

}  // namespace sph
