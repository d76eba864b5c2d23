#pragma once
// Walls of dummy particles for the consistent model (scene key walls = dummy-particles), after
// Adami, Hu & Adams (2012), "A generalized wall boundary condition for smoothed particle
// hydrodynamics", J. Comput. Phys. 231, 7057-7075. Layers of fixed particles on the lattice of the
// particle spacing lie on and outside the box's sides, thick enough to fill the kernel's support of
// any fluid particle inside. Each step their pressure is extrapolated from the fluid around them
// (eq. 27, with gravity), their density follows from it by the equation of state (eq. 28), and the
// fluid feels them through the same pair terms as its own particles: the wall surface lies half a
// spacing inside the box, where the fluid's first row would have its next.

#include <cstdint>
#include <vector>

#include "sph/data/domain.hpp"
#include "sph/data/particles.hpp"
#include "sph/data/thread_shares.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/model/terms.hpp"

namespace sph {

/// Each fluid particle's wall partners within the support, in the fluid's slot order: those of
/// slot i are partner[first[i]] to partner[first[i + 1] - 1], increasing.
struct WallPairs {
    std::vector<std::size_t> first;
    std::vector<std::uint32_t> partner;
};

class BoundaryParticles {
public:
    /// The layers of the box's walls for a particle spacing [m] and a kernel support [m]: as many
    /// as the support spans (the outermost within a spacing of its reach from the first fluid row),
    /// the bottom and top walls spanning the corners. `no_slip`: the fluid's velocity is mirrored
    /// in the walls for the viscous terms (Adami eq. 22); otherwise the walls add no viscous force
    /// and are at rest for the artificial viscosity.
    BoundaryParticles(const Domain& box, double spacing, double support, bool no_slip);

    std::size_t size() const { return x_.size(); }
    const std::vector<double>& x() const { return x_; }
    const std::vector<double>& y() const { return y_; }
    int layers() const { return layers_; }

    /// Adds every wall particle's kernel term to the density of the fluid particles within the
    /// support (rho_i = m sum_j W_ij over fluid and walls, Adami eq. 9) and lists the pairs.
    void add_to_densities(Particles& fluid, const WendlandKernel& kernel, double mass);

    /// The walls' pressure, density and velocity from the fluid around them (Adami eqs. 22, 27,
    /// 28), for the pair terms, in two halves. First the sums over the fluid within the support of
    /// each wall particle: `fluid` with the pressures of this step, `vx`, `vy` the velocities the
    /// viscous terms use, g [m/s^2] towards -y. On more than one rank, a wall particle's sums are
    /// complete on the rank that owns its cell (wall_cell) and go from there to its neighbours.
    void sum_fluid(const Particles& fluid, const double* vx, const double* vy, const WendlandKernel& kernel, double g);
    /// The sums, sum_width per wall particle: its weight, pressure and weighted velocities.
    std::vector<double>& fluid_sums() { return sums_; }
    static constexpr std::size_t sum_width = 4;
    /// Then the fields from the sums. Walls with no fluid near have pressure 0.
    void set_fields(const TaitEquation& equation, double mass);

    const WallPairs& pairs() const { return pairs_; }
    /// The walls as the pair terms read them (terms.hpp): the fields set_fields() set.
    PairFields fields(double mass) const;

private:
    // One side's particles, sorted along it: the partners of a fluid particle are a range of it.
    struct Side {
        std::vector<std::uint32_t> index;  // wall particle indices, by their coordinate along the side
        std::vector<double> along;         // that coordinate [m]
        bool horizontal;                   // bottom or top: along is x
        double line;                       // the side's line (x or y) [m]
        bool low;                          // bottom or left
    };
    bool no_slip_;
    int layers_;
    std::vector<double> x_, y_;
    std::vector<Side> sides_;
    WallPairs pairs_;
    // Extrapolated each step.
    std::vector<double> sums_;  // sum_width per wall particle
    std::vector<double> vx_, vy_, p_, rho_, volume_, pressure_term_;
};

/// The walls of a scene with walls = dummy-particles: its box, spacing, support and wall-slip.
BoundaryParticles boundary_particles_of(const Scene& scene);

}  // namespace sph
