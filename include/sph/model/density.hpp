#pragma once
// Steps 1 and 2 of model.md: densities by the kernel sum, pressures by the equation of state.

#include <vector>

#include "sph/data/cell_grid.hpp"
#include "sph/data/particles.hpp"
#include "sph/data/row_bands.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/model/kernels.hpp"

namespace sph {

/// Step 1: rho_i = sum_j m phi_d(r_ij), self term included, for every particle [kg/m^3], and the
/// interacting pairs found on the way, in each band's list, for the force pass. `particles` must be
/// in the grid's order (CellGrid::bin); `bands` are split from the grid here, and run on threads
/// of their own.
void compute_density(Particles& particles, const CellGrid& grid, const Kernels& kernels, double mass, RowBands& bands);

/// The same with the consistent model's kernel (consistent_model.hpp).
void compute_density(Particles& particles, const CellGrid& grid, const WendlandKernel& kernel, double mass,
                     RowBands& bands);

/// Step 2, and the volumes m / rho_j that the pair terms use [m^3], the particles shared as `threading` allows.
void compute_pressure(Particles& particles, double k, double rho0, double mass, std::vector<double>& volume,
                      const Threading& threading = {});

/// The consistent model's pressures by Tait's equation, the volumes m / rho and the pressure
/// force's m p / rho^2, one per particle.
void compute_pressure(Particles& particles, const TaitEquation& equation, double mass, std::vector<double>& volume,
                      std::vector<double>& pressure_term, const Threading& threading = {});

}  // namespace sph
