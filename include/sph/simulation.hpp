#pragma once
// The time-stepping skeleton of model.md: a fixed sequence of named, timed stages. What varies
// between scenes (terms, walls) is chosen once at construction, not tested inside the loop.

#include <cstddef>

#include "sph/cell_grid.hpp"
#include "sph/comm.hpp"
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

class Simulation {
public:
    /// Places the particles, rescales the mass (model.md, "Before the first step") and evaluates
    /// densities, pressures and energies of the initial state.
    Simulation(const Scene& scene, Comm& comm);

    /// Advances by one time step.
    void step();

    const Scene& scene() const { return scene_; }
    const ModelParams& params() const { return scene_.params; }
    Comm& comm() const { return comm_; }
    /// Owned particles, in cell order; the fields rho and p belong to the start of the last step.
    const Particles& particles() const { return particles_; }
    /// Particles over all ranks.
    std::size_t global_count() const { return global_count_; }
    double mass() const { return mass_; }  ///< [kg per m of depth]
    long steps_done() const { return steps_done_; }
    long total_steps() const { return total_steps_; }
    double time() const { return static_cast<double>(steps_done_) * scene_.params.dt; }  ///< [s]
    /// Energies after the last step (or of the initial state).
    const Energies& energies() const { return energies_; }
    StageTimers& timers() { return timers_; }
    const StageTimers& timers() const { return timers_; }

private:
    void bin_and_density(double mass);
    Energies measure_energies();

    Scene scene_;
    Comm& comm_;
    Kernels kernels_;
    CellGrid grid_;
    Accelerations accelerations_;
    Walls walls_;
    Particles particles_;
    std::vector<double> volume_;
    std::size_t global_count_ = 0;
    double mass_ = 1.0;
    long steps_done_ = 0;
    long total_steps_ = 0;
    Energies energies_;
    StageTimers timers_;
    struct {
        int bin, density, pressure, forces, integrate, walls, energies;
    } stage_{};
};

}  // namespace sph
