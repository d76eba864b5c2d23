#pragma once
// The time-stepping skeleton of model.md: a fixed sequence of named, timed stages. What varies
// between scenes (terms, walls) is chosen once at construction, not tested inside the loop.
// On several ranks each owns a strip of cell columns (StripDecomposition) and sees its
// neighbours' particles of the adjacent columns as halo copies during the force evaluation.

#include <cstddef>
#include <stdexcept>

#include "sph/data/cell_grid.hpp"
#include "sph/parallel/comm.hpp"
#include "sph/parallel/decomposition.hpp"
#include "sph/model/density.hpp"
#include "sph/model/pair_loop.hpp"
#include "sph/model/integrator.hpp"
#include "sph/model/kernels.hpp"
#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/run/stage_timers.hpp"
#include "sph/model/time_step.hpp"

namespace sph {

struct Energies {
    double kinetic = 0.0;    ///< E_k = 1/2 m sum |v|^2 [J per m of depth]
    double potential = 0.0;  ///< E_p = m g sum y
    double total = 0.0;      ///< E_k + E_p
};

/// How evenly the particles were spread over the ranks.
struct LoadBalance {
    double mean_imbalance = 1.0;  ///< average over steps of (most owned on a rank) / (mean owned)
    double last_imbalance = 1.0;
    long rebalances = 0;  ///< times the cuts moved after the start
};

/// Thrown by Simulation::step on every rank when a step produced a state that is not physical
/// (non-finite values, speeds far beyond the sound speed, packing far beyond rho0, energy made by
/// the scheme, or, in adaptive mode, a stable step that collapsed). The simulation is then back at
/// its last good state. what() is the diagnosis on rank 0 and empty on the others.
class Unstable : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// How accurate the run was, beside what it cost: see Simulation::error_proxies.
struct ErrorProxies {
    double max_density_deviation = 0.0;   ///< largest |rho - rho0| / rho0 over particles and steps
    double mean_density_deviation = 0.0;  ///< its mean over particles and steps
    double wall_energy_removed = 0.0;     ///< kinetic energy the walls took [J per m of depth]
    double max_speed = 0.0;               ///< largest speed over particles and steps [m/s]
    double max_density = 0.0;             ///< largest density over particles and steps [kg/m^3]
};

class Simulation {
public:
    /// Places the particles, shares them among the ranks, rescales the mass (model.md, "Before
    /// the first step") and evaluates densities, pressures and energies of the initial state.
    /// Collective: every rank constructs its Simulation with the same scene.
    Simulation(const Scene& scene, Comm& comm);

    /// Advances by one time step. Collective. Throws Unstable (on every rank) when the new state is
    /// not physical; the simulation is then at its last good state and takes no further step.
    void step();
    /// Whether a step went unstable; instability() is then its diagnosis (on rank 0).
    bool went_unstable() const { return stopped_; }
    const std::string& instability() const { return instability_; }
    /// Whether the run has reached T.
    bool finished() const { return samples_done_ >= total_samples_; }

    /// Every particle of every rank, in id order, on rank 0; empty on the others. Collective.
    Particles gather() const;

    const Scene& scene() const { return scene_; }
    const ModelParams& params() const { return scene_.params; }
    Comm& comm() const { return comm_; }
    /// This rank's particles, in cell order; rho and p belong to the start of the last step. On
    /// more than one rank they include the halo copies of the last step: see owned().
    const Particles& particles() const { return particles_; }
    /// Whether particles()[k] is owned by this rank (always, on one rank).
    bool owned(std::size_t k) const { return is_owned_[k] != 0; }
    std::size_t owned_count() const { return owned_count_; }
    /// Particles over all ranks.
    std::size_t global_count() const { return global_count_; }
    double mass() const { return mass_; }  ///< [kg per m of depth]
    long steps_done() const { return steps_done_; }
    /// Output times reached: t = n dt for n = 1, 2, ... In fixed mode every step ends at one; in
    /// adaptive mode dt is the output interval and the steps in between are shorter.
    long samples_done() const { return samples_done_; }
    /// Whether the last step ended at an output time (always, in fixed mode).
    bool at_sample() const { return at_sample_; }
    double time() const { return time_; }  ///< [s]
    double last_dt() const { return dt_; }  ///< the last step's dt [s]
    /// The record of the limits over the run.
    const StepRecord& step_record() const { return tally_.record; }
    /// Fixed mode: the first step whose dt exceeded a stability bound (step -1: none).
    const LimitExcess& first_excess() const { return first_excess_; }
    /// Collective.
    ErrorProxies error_proxies() const;
    /// Energies after the last step (or of the initial state).
    const Energies& energies() const { return energies_; }
    /// The elastic energy of the initial state, m k sum (ln(rho/rho0) + rho0/rho - 1) [J per m of
    /// depth]: the energy of compression p = k (rho - rho0) stores, which E_k + E_p do not count.
    /// A run may turn it into motion, so E_k + E_p may exceed their start by this much.
    double initial_elastic_energy() const { return initial_elastic_; }
    /// The energy a run can set in motion: E_k(0), the initial elastic energy, and what a fall of
    /// every particle to the wall that gravity points at would free [J per m of depth].
    double energy_scale() const { return energy_scale_; }
    /// E_k + E_p and the elastic energy of the state after the first step, which the energy check
    /// starts from: the first step's walls may move particles started beyond the wall lines (and
    /// so change E_p and pack them). From then on E_k + E_p above baseline total + baseline elastic
    /// by more than energy_growth_tolerance x energy_scale() is a blow-up.
    struct EnergyBaseline {
        double total = 0.0, elastic = 0.0;
        bool set = false;
    };
    const EnergyBaseline& energy_baseline() const { return baseline_; }
    const StripDecomposition& decomposition() const { return decomposition_; }
    const LoadBalance& load_balance() const { return balance_; }
    StageTimers& timers() { return timers_; }
    const StageTimers& timers() const { return timers_; }

private:
    // The stages that bring the particles of the start of a step to densities and pressures.
    void prepare_neighbours(double mass);
    void rebalance_if_needed();
    void rebalance();
    void exchange_particles();
    template <typename Record>
    void exchange_particles_as();
    void classify_slots();
    void exchange_densities();
    Energies measure_energies();
    void check_new_state();
    void survey_state();
    double choose_dt();
    void keep_good_state();
    [[noreturn]] void fail(const std::string& problem);
    std::string diagnosis(const std::string& problem);

    Scene scene_;
    Comm& comm_;
    Kernels kernels_;
    CellGrid grid_;
    StripDecomposition decomposition_;
    Accelerations accelerations_;
    Walls walls_;
    Particles particles_;
    std::vector<double> volume_;
    std::size_t global_count_ = 0;
    double mass_ = 1.0;
    double initial_elastic_ = 0.0, energy_scale_ = 0.0;
    EnergyBaseline baseline_;
    double elastic_energy() const;
    long steps_done_ = 0;
    long samples_done_ = 0, total_samples_ = 0;
    bool at_sample_ = true;
    double time_ = 0.0, dt_ = 0.0;

    // The stability limits of the state at the start of the step and their record over the run.
    // The largest speed and whether a position or velocity is non-finite come from the energies'
    // pass at the end of a step; densities and accelerations from the survey after the forces.
    // Both are reduced over the ranks, so every rank takes the same decisions.
    StepLimits limits_;
    LimitExcess first_excess_;
    double max_speed_now_ = 0.0;
    bool motion_non_finite_ = false;
    // What the run has measured of itself so far, for run.json: kept with the good state and
    // restored with it, so that a failed step leaves no trace.
    struct Tally {
        StepRecord record;
        ExactSum density_deviation, wall_removed;  // the first in units of 2^-30
        double max_density_deviation = 0.0, max_speed = 0.0, max_density = 0.0;
    } tally_;
    std::vector<double> viscous_vx_, viscous_vy_;

    // The state at the start of the current step (owned particles only), to fall back to.
    struct GoodState {
        Particles particles;
        Energies energies;
        StepLimits limits;
        Tally tally;
        long steps = 0, samples = 0;
        double time = 0.0;
        bool at_sample = true, kept = false;
    } good_;
    bool stopped_ = false;
    std::string instability_;
    Energies energies_;
    LoadBalance balance_;
    double imbalance_sum_ = 0.0;
    long imbalance_samples_ = 0;

    // Which slots of the store this rank owns (the others are halo copies), which it keeps at
    // the next exchange, and, per rank, the slots whose densities it sends or receives.
    std::vector<std::uint8_t> is_owned_, keep_;
    std::size_t owned_count_ = 0;
    std::vector<std::vector<std::uint32_t>> send_slots_, recv_slots_;

    StageTimers timers_;
    struct {
        int exchange_particles, bin, density, exchange_densities, pressure, forces, survey, integrate, walls, energies;
    } stage_{};
};

}  // namespace sph
