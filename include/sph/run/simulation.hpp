#pragma once
// The time step of model.md as a fixed list of named, timed stages, each done by a part of its
// own: the halo exchange and the load balancer (parallel/), the density pass and the pair loop
// (model/), the stability guard, the snapshot of the last good state and the step controller.
// What varies between scenes (terms, walls, scheme, step mode, ranks) is chosen once, when the
// parts are built; the list of stages is the same for every scene.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/data/cell_grid.hpp"
#include "sph/data/particles.hpp"
#include "sph/data/row_bands.hpp"
#include "sph/data/scene.hpp"
#include "sph/model/initial_conditions.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/model/fluid_model.hpp"
#include "sph/model/integrator.hpp"
#include "sph/model/kernels.hpp"
#include "sph/model/pair_loop.hpp"
#include "sph/model/time_step.hpp"
#include "sph/parallel/comm.hpp"
#include "sph/parallel/halo_exchange.hpp"
#include "sph/parallel/load_balancer.hpp"
#include "sph/run/run_tally.hpp"
#include "sph/run/snapshot.hpp"
#include "sph/run/stability_guard.hpp"
#include "sph/run/stage_timers.hpp"
#include "sph/run/step_controller.hpp"

namespace sph {

/// Thrown by Simulation::step on every rank when a step produced a state that is not physical
/// (non-finite values, speeds far beyond the sound speed, packing far beyond rho0, energy made by
/// the scheme, or, in adaptive mode, a stable step that collapsed). The simulation is then back at
/// its last good state. what() is the diagnosis on rank 0 and empty on the others.
class Unstable : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Thrown by the Simulation's constructor on every rank when the initial state is already not
/// physical (non-finite energies, speeds beyond the blow-up threshold): bad input, not a blow-up.
/// what() is the description on rank 0 and empty on the others.
class BadInitialState : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The most particles one cell of h x h may hold in the initial state (a spacing of h / 32).
constexpr std::uint32_t max_particles_per_cell = 1024;

/// What the last step was: the dt taken, the limits it was chosen against, its largest
/// |rho - rho0| / rho0 (of the densities it computed) and the largest speed after it.
struct LastStep {
    double dt = 0.0;
    StepLimits limits;
    double max_density_deviation = 0.0, max_speed = 0.0;
};

class Simulation {
public:
    /// Places the particles, shares them among the ranks, rescales the mass (model.md, "Before
    /// the first step") and evaluates densities, pressures and energies of the initial state.
    /// Collective: every rank constructs its Simulation with the same scene. Throws
    /// BadInitialState when the initial state fails the checks every later state must pass.
    /// `threading`: how this rank's stages share its work among threads (thread_shares.hpp,
    /// row_bands.hpp); the results are the same bits with any.
    Simulation(const Scene& scene, Comm& comm, const Threading& threading = {});

    /// Advances by one time step. Collective. Throws Unstable (on every rank) when the new state is
    /// not physical; the simulation is then at its last good state and takes no further step.
    void step();
    /// Whether the run has reached T.
    bool finished() const { return controller_.finished(); }
    /// Whether a step went unstable; instability() is then its diagnosis (on rank 0).
    bool went_unstable() const { return stopped_; }
    const std::string& instability() const { return instability_; }

    /// The state at the start of the last step (or the initial state, before any step), which
    /// the simulation falls back to when a step goes unstable.
    const Snapshot& last_good_state() const { return good_; }
    /// Continues from `state` (a last_good_state() of this run): the steps that follow are those
    /// that followed it the first time, to the bit. Collective.
    void restore(const Snapshot& state);

    /// The state after the last step (or the initial state), whole: every particle in id order
    /// and the tally summed over the ranks, on rank 0 (particles empty on the others). What a
    /// checkpoint keeps: resume() continues from it on any number of ranks. Collective.
    Snapshot whole_state() const;
    /// Continues from `whole`, a whole_state() of a run of this scene, given on every rank: the
    /// steps that follow are those that followed it the first time, to the bit, whatever the
    /// number of ranks of either run. Collective.
    void resume(const Snapshot& whole);

    /// Asks the run to stop (from this rank): after the next step, stop_requested() is true on
    /// every rank, which then stop at the same state.
    void request_stop() { stop_wanted_ = true; }
    bool stop_requested() const { return motion_.stop_requested; }

    /// Every particle of every rank, in id order, on rank 0; empty on the others. Collective.
    Particles gather() const { return halo_.gather(particles_, global_count_, id_range_); }

    const Scene& scene() const { return scene_; }
    const ModelParams& params() const { return scene_.params; }
    Comm& comm() const { return comm_; }
    /// This rank's particles, in cell order; rho and p belong to the start of the last step. On
    /// more than one rank they include the halo copies of the last step: see owned().
    const Particles& particles() const { return particles_; }
    /// Whether particles()[k] is owned by this rank (always, on one rank).
    bool owned(std::size_t k) const { return halo_.owned(k); }
    std::size_t owned_count() const { return halo_.owned_count(); }
    /// Particles over all ranks (fewer than at the start once some were excluded).
    std::size_t global_count() const { return global_count_; }
    /// The particles the last step excluded for leaving the box (scene key exclude), over every
    /// rank; excluded_by_last_step() lists this rank's share of them (their state as they left).
    long excluded_count_of_last_step() const { return excluded_last_step_; }
    const Particles& excluded_by_last_step() const { return excluded_; }
    /// Particles excluded over the whole run.
    long excluded_total() const { return static_cast<long>(tally_.excluded); }
    /// Every rank's excluded_by_last_step(), in id order, on rank 0. Collective.
    Particles gather_excluded() const;
    double mass() const { return mass_; }  ///< [kg per m of depth]

    const StepClock& clock() const { return controller_.clock(); }
    long steps_done() const { return clock().steps; }
    double time() const { return clock().time; }  ///< [s]
    /// The record of the limits over the run.
    const StepRecord& step_record() const { return controller_.state().record; }
    /// Fixed mode: the first step whose dt exceeded a stability bound (step -1: none).
    const LimitExcess& first_excess() const { return controller_.state().first_excess; }
    /// The last step's figures, the same on every rank (zero before the first step of this process).
    const LastStep& last_step() const { return last_step_; }
    /// Energies after the last step (or of the initial state).
    const Energies& energies() const { return motion_.energies; }
    /// Collective.
    ErrorProxies error_proxies() const {
        return tally_.proxies(comm_, global_count_, step_record().steps(), mass_);
    }
    /// The elastic energy the fluid stores now (see elastic_energy) [J per m of depth]. Collective.
    double elastic_energy() const;
    /// The elastic energy of the initial state (see elastic_energy): a run may turn it into
    /// motion, so E_k + E_p may exceed their start by this much.
    double initial_elastic_energy() const { return initial_elastic_; }
    /// The energy a run can set in motion: E_k(0), the initial elastic energy, and what a fall of
    /// every particle to the wall that gravity points at would free, but no less than a fall of
    /// every particle by h [J per m of depth].
    double energy_scale() const { return guard_.energy_scale(); }
    /// E_k + E_p and the elastic energy after the first step: E_k + E_p above baseline total +
    /// baseline elastic by more than blow_up_energy x energy_scale() is a blow-up.
    const EnergyBaseline& energy_baseline() const { return guard_.baseline(); }
    const BlockDecomposition& decomposition() const { return balancer_.blocks(); }
    const LoadBalance& load_balance() const { return balancer_.statistics(); }
    /// What this rank sent to others in the steps' exchanges.
    const ExchangeTraffic& exchange_traffic() const { return halo_.traffic(); }
    const StageTimers& timers() const { return timers_; }
    const Threading& threading() const { return bands_.threading(); }
    /// The threads of this rank's steps from the next step on: between steps, on any rank alone,
    /// as the results do not depend on them.
    void set_threads(std::size_t threads) { bands_.set_threads(threads); }

private:
    void refuse_crowded_cells(const std::vector<Point>& positions) const;

    // The stages, in the order a step runs them.
    // migrate and halo (with a look at the balance when `balance`), bin, density, halo densities, pressure
    void prepare_neighbours(double mass, bool balance = true);
    void compute_forces();
    void survey_and_keep();
    void integrate(double dt);
    void exclude_escaped();
    void measure_and_check();

    void keep_good_state();
    // The derived fields a step's state holds besides positions, velocities and ids: those the
    // binning moves with the particles, and a state kept on one rank takes.
    Carried state_fields() const {
        return {.density_and_pressure = false,
                .accelerations = predict_velocities_,
                .density_offset = carries_density(scene_)};
    }
    [[noreturn]] void fail(Problem problem);

    Scene scene_;
    Comm& comm_;
    FluidModel model_;  // steps 1 and 2 of the scene's model
    std::vector<std::array<int, 2>> wall_cells_;  // walls of dummy particles on more than one rank
    CellGrid grid_;
    RowBands bands_;  // the pair passes' shares of the cells, with the pairs the density pass found
    LoadBalancer balancer_;
    HaloExchange halo_;
    Accelerations accelerations_;
    Walls walls_;
    StepController controller_;
    Particles particles_;
    std::size_t global_count_ = 0;
    std::size_t id_range_ = 0;  // ids are below it: the initial count
    Particles excluded_;        // this rank's share of the last step's exclusions
    long excluded_last_step_ = 0;
    double mass_ = 1.0;
    double initial_elastic_ = 0.0;
    StabilityGuard guard_;

    // The second-order scheme's viscous force takes velocities predicted with the step before's
    // accelerations, kept aside here while the forces write the new ones.
    bool predict_velocities_;
    std::vector<double> predicted_vx_, predicted_vy_, previous_ax_, previous_ay_;

    MotionSurvey motion_;  // of the state after the last step
    StepLimits limits_;    // of the step under way
    LastStep last_step_;
    RunTally tally_;
    Snapshot good_;
    // One rank: the state the step started from as the binning found it (every slot, before its
    // reordering), the next good state if the step's forces pass; after it is kept, the arrays
    // of the state kept before, which the next binning overwrites.
    Particles start_;
    bool stopped_ = false;
    bool stop_wanted_ = false;
    std::string instability_;

    StageTimers timers_;
    struct {
        int exchange_particles, bin, density, exchange_densities, pressure, forces, survey, integrate, walls, exclude,
            energies;
    } stage_{};
};

}  // namespace sph
