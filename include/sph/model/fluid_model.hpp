#pragma once
// Steps 1 and 2 of either model, and what its pair terms read: the one place that knows whether
// the coursework model (model.md) or the consistent model (consistent_model.hpp) runs. The
// simulation calls it in the same stages for both.

#include <functional>
#include <optional>
#include <vector>

#include "sph/data/cell_grid.hpp"
#include "sph/data/particles.hpp"
#include "sph/data/row_bands.hpp"
#include "sph/data/scene.hpp"
#include "sph/model/boundary_particles.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/model/kernels.hpp"
#include "sph/model/pair_loop.hpp"

namespace sph {

class FluidModel {
public:
    /// For `scene` with its speed of sound resolved (with_resolved_sound_speed).
    explicit FluidModel(const Scene& scene);

    /// The consistent model's mass, from the lattice (lattice_mass, or gradient_lattice_mass with
    /// continuity density); none in the coursework model,
    /// whose mass the densities at m = 1 set (model.md, "Before the first step").
    std::optional<double> lattice_mass() const;

    /// Step 1 for particles in the grid's order: densities, with the walls' terms, and the pairs.
    /// With continuity density, each particle's density is the kernel sum plus its rho_offset.
    void densities(Particles& particles, const CellGrid& grid, RowBands& bands, double mass);
    /// Step 2: pressures from the densities, and the volumes (and m p / rho^2) the terms read.
    void pressures(Particles& particles, double mass, const Threading& threading);

    /// Continuity density, after the first densities: every particle starts at its density of
    /// `by_id` (initial_densities), carrying what its kernel sum lacks or has beyond it.
    void start_densities(Particles& particles, const std::vector<double>& by_id) const;
    /// After the forces of a step of dt [s]: the density diffusion's change of each particle's own part.
    void advance_densities(Particles& particles, double dt, const Threading& threading) const;

    PairInputs pair_inputs(double mass) {
        return {volume_, pressure_term_, mass, diffuses_ ? density_rate_.data() : nullptr};
    }
    /// Completes each wall particle's fluid sums (BoundaryParticles::fluid_sums, `width` values
    /// each) from the rank that owns its cell; empty on one rank.
    using ShareWallSums = std::function<void(std::vector<double>& sums, std::size_t width)>;
    /// The walls' fields for this step's forces, extrapolated from the fluid's pressures and the
    /// velocities (vx, vy) the viscous terms use; null without walls of dummy particles.
    const WallInputs* wall_inputs(const Particles& particles, const double* vx, const double* vy, double mass,
                                  const ShareWallSums& share = {});
    /// Walls of dummy particles, or null.
    const BoundaryParticles* walls() const { return boundary_ ? &*boundary_ : nullptr; }

private:
    Model model_;
    double k_, rho0_, g_;
    Kernels kernels_;           // the coursework model's
    WendlandKernel wendland_;   // the consistent model's
    TaitEquation tait_;
    double spacing_;
    std::optional<BoundaryParticles> boundary_;  // walls = dummy-particles
    std::optional<WallInputs> walls_;
    bool carries_density_, diffuses_;
    std::vector<double> volume_, pressure_term_, density_rate_;
};

}  // namespace sph
