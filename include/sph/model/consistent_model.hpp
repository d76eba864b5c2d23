#pragma once
// The physics of the consistent model (scene key model = consistent): the weakly compressible SPH
// of the field, built from parts whose sources are cited where they are defined. Its kernel carries
// its own gradient, its pressure force conserves momentum and energy, and its equation of state is
// Tait's; the terms that use them are in consistent_terms.hpp.
//
// Lengths: the particle spacing s is the scene's `spacing` (h when 0), the smoothing length is
// smoothing_per_spacing * s, and the kernel's support is twice that. The walls and the initial grid
// keep the coursework's meaning of h: the wall line h inside the box, the grid h from the walls.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "sph/data/scene.hpp"
#include "sph/model/initial_conditions.hpp"
#include "sph/model/kernels.hpp"

namespace sph {

/// The default smoothing length per particle spacing (the scene's smoothing-ratio). 1.3 gives
/// about 21 neighbours in 2-D, the choice of DualSPHysics' 2-D examples (coefh = 0.92 of sqrt(2) s)
/// and of Monaghan (2005, section 4), and the one the stability map covers.
constexpr double smoothing_per_spacing = 1.3;
static_assert(smoothing_per_spacing == ConsistentParams{}.smoothing_ratio);

/// The particle spacing of the scene's grids [m]: its `spacing` key, or h.
inline double particle_spacing(const Scene& scene) {
    return scene.particles.spacing > 0 ? scene.particles.spacing : scene.params.h;
}
/// The smoothing length of the consistent model [m].
inline double smoothing_length(const Scene& scene) {
    return scene.consistent.smoothing_ratio * particle_spacing(scene);
}
/// The radius within which particles interact [m]: h in the coursework model, twice the smoothing
/// length in the consistent one. The cell grid and the pair lists are built on it.
inline double support_radius(const Scene& scene) {
    return scene.model == Model::consistent ? 2.0 * smoothing_length(scene) : scene.params.h;
}

/// Whether the particles carry a density of their own: the consistent model's continuity density
/// (Particles::rho_offset, fluid_model.hpp).
inline bool carries_density(const Scene& scene) {
    return scene.model == Model::consistent && scene.consistent.density == DensityMode::continuity;
}
/// Whether the step diffuses that density (delta-SPH, consistent_terms.hpp).
inline bool diffuses_density(const Scene& scene) {
    return carries_density(scene) && scene.consistent.delta > 0;
}

/// The consistent model's speed of sound [m/s]: the scene's c0, or, when 0, ten times the largest
/// speed the scene can reach by falling (from its highest particle to the floor's wall line) or
/// is thrown with, so that the density varies by about 1 % (Monaghan 1994: Mach 0.1); at least
/// 1 m/s. The same on every rank: it depends only on the scene.
double resolved_sound_speed(const Scene& scene);
/// The scene with its c0 resolved (consistent model), so that later uses cost nothing.
inline Scene with_resolved_sound_speed(Scene scene) {
    if (scene.model == Model::consistent) scene.consistent.c0 = resolved_sound_speed(scene);
    return scene;
}

/// Wendland's C2 kernel in 2-D (Wendland 1995; the 2-D normalisation of Dehnen & Aly 2012, table 1)
/// for a support radius H = 2 x the smoothing length, q = r / H:
///   W(r) = 7 / (pi H^2) (1 - q)^4 (1 + 4 q),   grad_i W = -140 / (pi H^4) (1 - q)^3 r_ij,
/// both for q < 1, zero beyond. The gradient is the kernel's own and is finite at r = 0.
struct WendlandKernel {
    explicit WendlandKernel(double support)
        : h(support),
          h2(support * support),
          inverse_h(1.0 / support),
          density_coefficient(7.0 / (std::numbers::pi * support * support)),
          gradient_coefficient(140.0 / (std::numbers::pi * support * support * support * support)) {}

    double h, h2, inverse_h;      ///< the support radius H [m], H^2, 1 / H
    double density_coefficient;   ///< 7 / (pi H^2) [1/m^2]
    double gradient_coefficient;  ///< 140 / (pi H^4) [1/m^4]

    /// (1 - q)^4 (1 + 4 q) for r^2 < H^2, +0 beyond: loops sum it and multiply by m 7 / (pi H^2)
    /// once. Of one r^2 or of two at once (lanes.hpp).
    template <typename Value>
    Value density_shape(Value r2) const {
        const Value q = square_root(r2) * inverse_h;
        const Value t = 1.0 - q;
        return keep_if(r2 < h2, t * t * t * t * (1.0 + 4.0 * q));
    }
    /// W(r) [1/m^2].
    double value(double r) const { return density_coefficient * density_shape(r * r); }
    /// (1 - q)^3, in the support: grad_i W = -gradient_coefficient (1 - q)^3 r_ij.
    static double gradient_shape(double q) {
        const double t = 1.0 - q;
        return t * t * t;
    }
};

/// The mass per particle [kg per m of depth] that gives a particle inside a square lattice of the
/// spacing s the density rho0 by the kernel sum: rho0 / sum over the lattice of W. Independent of
/// the scene's particles, so the resting bulk starts at rho0 and the free surface lower.
double lattice_mass(const WendlandKernel& kernel, double spacing, double rho0);
/// The mass per particle [kg per m of depth] for which the symmetric pressure force of a linear
/// pressure on that lattice is the exact gradient: rho0 / (C sum over the lattice of (1 - q)^3 y^2).
/// It is 2.7 % above rho0 s^2 and 3.8 % above lattice_mass at 1.3 spacings per smoothing length
/// (the lattice's quadrature of the kernel and of its gradient's moment differ). Continuity density
/// starts every particle at rho0 whatever the mass, so there the mass is chosen for the forces:
/// with lattice_mass, a resting tank's pressure grows 4 % faster with depth than rho0 g.
double gradient_lattice_mass(const WendlandKernel& kernel, double spacing, double rho0);

/// Tait's equation of state (Batchelor 1967; Monaghan 1994, eq. 3.4) with gamma = 7:
///   p = B ((rho / rho0)^7 - 1) + p_b,   B = c0^2 rho0 / 7,
/// held at 0 from below: the summation density under-counts at a free surface, and a pull there
/// would draw the surface's particles into clumps (the tensile instability).
struct TaitEquation {
    static constexpr double gamma = 7.0;
    TaitEquation(double c0, double rho0, double background)
        : rho0(rho0), inverse_rho0(1.0 / rho0), stiffness(c0 * c0 * rho0 / gamma), background(background) {}

    double rho0, inverse_rho0;
    double stiffness;   ///< B [Pa]
    double background;  ///< p_b [Pa]

    double pressure(double rho) const {
        const double x = rho * inverse_rho0;
        const double x2 = x * x, x3 = x2 * x;
        return std::max(stiffness * (x3 * x3 * x - 1.0) + background, 0.0);
    }
    /// The density of a pressure p >= 0 [kg/m^3], the equation inverted (below the pressure it
    /// holds at 0, the density where it reaches 0).
    double density(double p) const {
        return rho0 * std::pow(std::max((p - background) / stiffness + 1.0, 0.0), 1.0 / gamma);
    }
    /// The energy per unit mass the equation stores at rho: the integral of p / rho^2 from rho0
    /// to rho [J/kg], the potential whose gradient the symmetric pressure force is, so that
    /// E_k + E_p + m sum_i elastic_energy(rho_i) is what an inviscid run conserves.
    double elastic_energy(double rho) const;
};

/// The consistent model's equation for a scene whose c0 is resolved (with_resolved_sound_speed).
inline TaitEquation tait_equation_of(const Scene& scene) {
    return {scene.consistent.c0, scene.params.rho0, scene.consistent.background_pressure};
}

/// The densities the particles of a scene whose c0 is resolved start at with continuity density,
/// for its `positions` (initial_positions, in id order): a fluid held up by the floor starts at rest, as a
/// column behind a dam gate does. Under gravity, a particle of a column of particles that stands
/// on the floor (the lattice's column within half a spacing of its x, each particle within 1.5
/// spacings of the one below, the lowest within 1.5 of the floor's wall line) starts at Tait's
/// density of the hydrostatic pressure rho0 g (H - y) (plus p_b), H the column's top plus half a
/// spacing; any other particle (of a falling block, a drop) at rho0.
std::vector<double> initial_densities(const Scene& scene, const std::vector<Point>& positions);

}  // namespace sph
