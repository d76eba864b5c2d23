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
    /// This rank's particles, in cell order; rho and p belong to the start of the last step.
    const Particles& particles() const { return particles_; }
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
    void migrate();
    void send_halo_positions();
    void record_halo_slots();
    void send_halo_densities();
    void drop_halos();
    Energies measure_energies();

    Scene scene_;
    Comm& comm_;
    Kernels kernels_;
    CellGrid grid_;
    StripDecomposition decomposition_;
    Accelerations accelerations_;
    Walls walls_;
    Particles particles_;
    std::vector<double> volume_, scratch_;
    std::size_t global_count_ = 0;
    double mass_ = 1.0;
    long steps_done_ = 0;
    long total_steps_ = 0;
    Energies energies_;
    LoadBalance balance_;
    double imbalance_sum_ = 0.0;
    long imbalance_samples_ = 0;

    // Halo bookkeeping of the current step: the store holds `owned_` owned particles, then halo
    // copies received from each rank in rank order (halo_begin_[s] is where rank s's start).
    std::size_t owned_ = 0;
    std::vector<std::size_t> halo_begin_;
    std::vector<std::vector<std::uint32_t>> halo_sent_;                // per rank, owned slots sent as halo
    std::vector<std::vector<std::uint32_t>> send_slots_, recv_slots_;  // the same, after binning
    std::vector<std::uint8_t> is_owned_;

    StageTimers timers_;
    struct {
        int migrate, halo_positions, bin, density, halo_density, pressure, forces, integrate, walls, energies;
    } stage_{};
};

}  // namespace sph
