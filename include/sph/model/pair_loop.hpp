#pragma once
// Steps 3 to 6 of model.md for the terms a scene has: one generic loop over the interacting pairs,
// instantiated for every subset of the evaluators in terms.hpp and chosen once, at construction.
// A scene without viscosity never runs viscous code; one with no pair term runs no pair loop.

#include <memory>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/data/row_bands.hpp"
#include "sph/data/scene.hpp"
#include "sph/model/boundary_particles.hpp"

namespace sph {

/// What the pair terms read beside the particles' own fields: the volumes m / rho_j, the
/// consistent model's m p / rho^2 (empty in the coursework model) and the mass; and where the
/// density diffusion writes the density's rate [kg/m^3/s], one per particle (null without it).
struct PairInputs {
    const std::vector<double>& volume;
    const std::vector<double>& pressure_term;
    double mass;
    double* density_rate = nullptr;
};

/// Walls of dummy particles (boundary_particles.hpp): each fluid particle's wall partners and the
/// walls' fields, which the terms read as they read a fluid partner's.
struct WallInputs {
    const WallPairs& pairs;
    PairFields fields;
};

class Accelerations {
public:
    /// The loop for the scene's model and terms.
    explicit Accelerations(const Scene& scene);
    ~Accelerations();
    Accelerations(Accelerations&&) noexcept;
    Accelerations& operator=(Accelerations&&) noexcept;

    /// a_i = (sum of the terms' forces on i) / rho_i [m/s^2] into particles.ax, particles.ay, for
    /// particles in the grid's order with densities, pressures, volumes (m / rho) and the bands'
    /// pairs of the density pass known, each band on its own thread. The viscous term uses the
    /// velocities (viscous_vx, viscous_vy), one per particle: particles.vx and particles.vy in the
    /// coursework scheme, velocities predicted to the whole step otherwise.
    /// With `walls`, each particle also takes the terms of its wall partners, after its own.
    void compute(Particles& particles, const RowBands& bands, const PairInputs& inputs, const double* viscous_vx,
                 const double* viscous_vy, const WallInputs* walls = nullptr);
    void compute(Particles& particles, const RowBands& bands, const PairInputs& inputs,
                 const WallInputs* walls = nullptr) {
        compute(particles, bands, inputs, particles.vx.data(), particles.vy.data(), walls);
    }

    class Pass;  // the loop for one subset of the terms

private:
    std::unique_ptr<Pass> pass_;
};

}  // namespace sph
