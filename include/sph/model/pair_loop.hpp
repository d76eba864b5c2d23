#pragma once
// Steps 3 to 6 of model.md for the terms a scene has: one generic loop over the interacting pairs,
// instantiated for every subset of the evaluators in terms.hpp and chosen once, at construction.
// A scene without viscosity never runs viscous code; one with no pair term runs no pair loop.

#include <memory>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/data/row_bands.hpp"
#include "sph/data/scene.hpp"

namespace sph {

class Accelerations {
public:
    Accelerations(const ModelParams& params, const Terms& terms);
    ~Accelerations();
    Accelerations(Accelerations&&) noexcept;
    Accelerations& operator=(Accelerations&&) noexcept;

    /// a_i = (sum of the terms' forces on i) / rho_i [m/s^2] into particles.ax, particles.ay, for
    /// particles in the grid's order with densities, pressures, volumes (m / rho) and the bands'
    /// pairs of the density pass known, each band on its own thread. The viscous term uses the
    /// velocities (viscous_vx, viscous_vy), one per particle: particles.vx and particles.vy in the
    /// coursework scheme, velocities predicted to the whole step otherwise.
    void compute(Particles& particles, const RowBands& bands, const std::vector<double>& volume,
                 const double* viscous_vx, const double* viscous_vy);
    void compute(Particles& particles, const RowBands& bands, const std::vector<double>& volume) {
        compute(particles, bands, volume, particles.vx.data(), particles.vy.data());
    }

    class Pass;  // the loop for one subset of the terms

private:
    std::unique_ptr<Pass> pass_;
};

}  // namespace sph
