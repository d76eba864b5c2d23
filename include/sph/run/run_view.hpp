#pragma once
// What observers see of a run: its figures and its particles, read-only. No communicator, no halo
// slots, no timers to write to: the collective calls an observer may make are named here.

#include <string>
#include <utility>
#include <vector>

#include "sph/run/simulation.hpp"

namespace sph {

class RunView {
public:
    /// `loop_timers`: the stages the loop times itself ("observe"), reported after the solver's.
    /// `failure`: where the loop says why an output failed (null: never).
    RunView(const Simulation& simulation, const StageTimers& loop_timers, const std::string* failure = nullptr)
        : simulation_(simulation), loop_timers_(loop_timers), failure_(failure) {}

    const Scene& scene() const { return simulation_.scene(); }
    const ModelParams& params() const { return simulation_.params(); }
    const StepClock& clock() const { return simulation_.clock(); }
    const Energies& energies() const { return simulation_.energies(); }
    double mass() const { return simulation_.mass(); }
    std::size_t particle_count() const { return simulation_.global_count(); }
    bool went_unstable() const { return simulation_.went_unstable(); }
    /// Why the run stopped on an output's failure (a write, the X server); empty otherwise. The
    /// observers' finish sees it set, on the rank that failed.
    std::string failure() const { return failure_ != nullptr ? *failure_ : std::string(); }
    /// Whether the run was asked to stop and stopped early (known after the step it stopped at).
    bool interrupted() const { return simulation_.stop_requested(); }
    const std::string& instability() const { return simulation_.instability(); }
    const StepRecord& step_record() const { return simulation_.step_record(); }
    const LastStep& last_step() const { return simulation_.last_step(); }
    const LimitExcess& first_excess() const { return simulation_.first_excess(); }
    double initial_elastic_energy() const { return simulation_.initial_elastic_energy(); }
    /// Collective.
    double elastic_energy() const { return simulation_.elastic_energy(); }
    double energy_scale() const { return simulation_.energy_scale(); }
    const EnergyBaseline& energy_baseline() const { return simulation_.energy_baseline(); }
    const LoadBalance& load_balance() const { return simulation_.load_balance(); }
    const BlockDecomposition& decomposition() const { return simulation_.decomposition(); }
    /// The exchanges' messages and bytes summed over the ranks (exchange counts are every
    /// rank's own, the same on all). Collective.
    ExchangeTraffic exchange_traffic() const;

    /// Whether this rank writes the files (rank 0).
    bool writes_files() const { return simulation_.comm().rank() == 0; }
    int ranks() const { return simulation_.comm().size(); }
    std::size_t threads_per_rank() const { return simulation_.threading().threads; }
    /// The threads of this rank's steps, for an observer's work between steps.
    const Threading& threading() const { return simulation_.threading(); }

    /// Every particle, in id order, on the rank that writes files; empty elsewhere. Collective.
    Particles gather() const { return simulation_.gather(); }
    /// The particles the last step removed for leaving the box (the same count on every rank),
    /// and over the run.
    long excluded_by_last_step() const { return simulation_.excluded_count_of_last_step(); }
    long excluded_total() const { return simulation_.excluded_total(); }
    /// The last step's excluded particles as they left, in id order, on the rank that writes
    /// files. Collective.
    Particles gather_excluded() const { return simulation_.gather_excluded(); }
    /// Collective.
    ErrorProxies error_proxies() const { return simulation_.error_proxies(); }
    /// Seconds per stage on this rank: the step's, then the loop's.
    std::vector<std::pair<std::string, double>> stage_seconds() const;
    /// Every rank's stage_seconds(), indexed by rank, on the rank that writes files. Collective.
    std::vector<std::vector<std::pair<std::string, double>>> stage_seconds_per_rank() const;

private:
    const Simulation& simulation_;
    const StageTimers& loop_timers_;
    const std::string* failure_;
};

}  // namespace sph
