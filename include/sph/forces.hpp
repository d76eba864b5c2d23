#pragma once
// Density, pressure and acceleration passes over the cell grid (model.md steps 1 to 6).

#include <vector>

#include "sph/cell_grid.hpp"
#include "sph/kernels.hpp"
#include "sph/particles.hpp"
#include "sph/scene.hpp"

namespace sph {

/// Step 1: rho_i = sum_j m phi_d(r_ij), self term included, for every particle [kg/m^3].
/// `particles` must be in the grid's order (CellGrid::bin).
void compute_density(Particles& particles, const CellGrid& grid, const Kernels& kernels, double mass);

/// Step 2, and the volumes m / rho_j that the pair terms use [m^3].
void compute_pressure(Particles& particles, double k, double rho0, double mass, std::vector<double>& volume);

/// Steps 3 to 6 for the terms a scene has. The choice of pair loop is made once, at construction:
/// a scene without viscosity never runs viscous code, one with neither pair term runs no pair loop.
class Accelerations {
public:
    Accelerations(const ModelParams& params, const Terms& terms);

    /// a_i = (F^p_i + F^v_i + F^g_i) / rho_i [m/s^2] into particles.ax, particles.ay. The viscous
    /// term uses the velocities (viscous_vx, viscous_vy), one per particle: particles.vx and
    /// particles.vy in the coursework scheme, velocities predicted to the whole step otherwise.
    void compute(Particles& particles, const CellGrid& grid, const Kernels& kernels, const std::vector<double>& volume,
                 const double* viscous_vx, const double* viscous_vy) const;
    void compute(Particles& particles, const CellGrid& grid, const Kernels& kernels,
                 const std::vector<double>& volume) const {
        compute(particles, grid, kernels, volume, particles.vx.data(), particles.vy.data());
    }

private:
    using PairLoop = void (*)(Particles&, const CellGrid&, const Kernels&, const std::vector<double>&,
                              const double* vx, const double* vy, double mu, double g);
    PairLoop pair_loop_;
    double mu_, g_;
};

}  // namespace sph
