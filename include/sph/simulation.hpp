#pragma once
// The time-stepping skeleton of model.md: a fixed sequence of named, timed stages. What varies
// between scenes (terms, walls) is chosen once at construction, not tested inside the loop.
// On several ranks each owns a strip of cell columns (StripDecomposition) and sees its
// neighbours' particles of the adjacent columns as halo copies during the force evaluation.

#include <cstddef>

#include "sph/cell_grid.hpp"
#include "sph/comm.hpp"
#include "sph/decomposition.hpp"
#include "sph/forces.hpp"
#include "sph/integrator.hpp"
#include "sph/kernels.hpp"
#include "sph/particles.hpp"
#include "sph/scene.hpp"
#include "sph/stage_timers.hpp"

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

class Simulation {
public:
    /// Places the particles, shares them among the ranks, rescales the mass (model.md, "Before
    /// the first step") and evaluates densities, pressures and energies of the initial state.
    /// Collective: every rank constructs its Simulation with the same scene.
    Simulation(const Scene& scene, Comm& comm);

    /// Advances by one time step. Collective.
    void step();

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
    long total_steps() const { return total_steps_; }
    double time() const { return static_cast<double>(steps_done_) * scene_.params.dt; }  ///< [s]
    /// Energies after the last step (or of the initial state).
    const Energies& energies() const { return energies_; }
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
    void classify_slots();
    void exchange_densities();
    Energies measure_energies();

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
    long steps_done_ = 0;
    long total_steps_ = 0;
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
        int exchange_particles, bin, density, exchange_densities, pressure, forces, integrate, walls, energies;
    } stage_{};
};

}  // namespace sph
