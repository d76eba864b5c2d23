#pragma once
// The three kernels of model.md (steps 1, 3 and 4) and the pair terms built on them. Each function
// is pure and works on one pair, so tests can check it in isolation and the loops (density.cpp,
// pair_loop.cpp) only decide which pairs to visit.

#include <bit>
#include <cstdint>
#include <numbers>

#include "sph/model/lanes.hpp"

namespace sph {

/// `value` where `keep` holds, +0.0 elsewhere, by masking bits: no branch, and a NaN or infinity
/// computed for a pair that does not interact never leaks into a sum.
inline double keep_if(bool keep, double value) {
    return std::bit_cast<double>(std::bit_cast<std::uint64_t>(value) & (std::uint64_t{0} - keep));
}

/// Kernel constants for one support radius h [m].
struct Kernels {
    explicit Kernels(double h)
        : h(h),
          h2(h * h),
          inverse_h(1.0 / h),
          inverse_h2(1.0 / (h * h)),
          density_coefficient(4.0 / (std::numbers::pi * h * h)),
          pressure_coefficient(30.0 / (std::numbers::pi * h * h * h)),
          viscous_coefficient(40.0 / (std::numbers::pi * h * h * h * h)) {}

    double h, h2, inverse_h, inverse_h2;
    double density_coefficient;   ///< 4 / (pi h^2)
    double pressure_coefficient;  ///< 30 / (pi h^3)
    double viscous_coefficient;   ///< 40 / (pi h^4)

    /// Step 1: phi_d(r) = 4 / (pi h^2) (1 - q^2)^3 for q < 1, from r^2 [m^2].
    double density(double r2) const {
        if (!(r2 < h2)) return 0.0;
        const double t = 1.0 - r2 * inverse_h2;
        return density_coefficient * t * t * t;
    }
    /// The shape (1 - q^2)^3 alone: loops sum it and multiply by m * 4 / (pi h^2) once. Of one
    /// r^2 or of two at once (lanes.hpp).
    template <typename Value>
    Value density_shape(Value r2) const {
        const Value t = 1.0 - r2 * inverse_h2;
        return keep_if(r2 < h2, t * t * t);
    }
    /// Step 3: magnitude factor of grad phi_p = -30 / (pi h^3) r_ij (1 - q)^2 / q, i.e. the value
    /// that multiplies r_ij [1/m^4]. Zero for coincident particles, where the direction is undefined.
    double pressure_gradient_factor(double r) const {
        if (!(r > 0.0) || !(r < h)) return 0.0;
        const double q = r * inverse_h;
        return -pressure_coefficient * (1.0 - q) * (1.0 - q) / q;
    }
    /// Step 4: laplacian of phi_v = 40 / (pi h^4) (1 - q) [1/m^4], finite at r = 0.
    double viscous_laplacian(double r) const {
        if (!(r < h)) return 0.0;
        return viscous_coefficient * (1.0 - r * inverse_h);
    }
};

/// Step 2: the equation of state p = k (rho - rho0) [Pa].
inline double pressure_of(double rho, double k, double rho0) {
    return k * (rho - rho0);
}

/// Step 3, one pair, without the constant factor: F^p_i = -sum_j (m / rho_j) (p_i + p_j) / 2 grad phi_p
/// with grad phi_p = -30 / (pi h^3) r_ij (1 - q)^2 / q equals pressure_scale(h) * sum_j s_ij r_ij with
/// s_ij = (m / rho_j) (p_i + p_j) (1 - q)^2 / q. `interacts` is false for pairs at q >= 1 and for
/// coincident particles (r = 0), whose direction is undefined: they add exactly zero, never NaN.
/// Written without branches, so the loop over candidates has no unpredictable jumps.
inline double pressure_pair(bool interacts, double q, double volume_j, double p_i, double p_j);

/// The factors of one pair for both of its particles: s_ij (on i) and s_ji (on j).
struct PairFactors {
    double on_i, on_j;
};

/// pressure_pair for (i, j) and (j, i) at once: they share p_i + p_j and the shape in q.
inline PairFactors pressure_pairs(bool interacts, double q, double volume_i, double volume_j, double p_i, double p_j) {
    const double one_minus_q = 1.0 - q;
    const double pressures = p_i + p_j, shape = one_minus_q * one_minus_q / q;
    return {keep_if(interacts, volume_j * pressures * shape), keep_if(interacts, volume_i * pressures * shape)};
}
inline double pressure_pair(bool interacts, double q, double volume_j, double p_i, double p_j) {
    return pressure_pairs(interacts, q, volume_j, volume_j, p_i, p_j).on_i;
}
/// 1/2 * 30 / (pi h^3): the two minus signs of step 3 cancel.
inline double pressure_scale(const Kernels& kernels) {
    return 0.5 * kernels.pressure_coefficient;
}

/// Step 4, one pair, without the constant factor: F^v_i = -mu sum_j (m / rho_j) v_ij lap phi_v with
/// lap phi_v = 40 / (pi h^4) (1 - q) equals viscous_scale * sum_j s_ij v_ij, s_ij = (m / rho_j) (1 - q).
/// Well defined at r = 0, so coincident particles interact.
/// viscous_pair for (i, j) and (j, i) at once, both in the support.
inline PairFactors viscous_pairs(double q, double volume_i, double volume_j) {
    const double shape = 1.0 - q;
    return {volume_j * shape, volume_i * shape};
}
inline double viscous_pair(bool in_support, double q, double volume_j) {
    return keep_if(in_support, viscous_pairs(q, volume_j, volume_j).on_i);
}
/// -mu * 40 / (pi h^4).
inline double viscous_scale(const Kernels& kernels, double mu) {
    return -mu * kernels.viscous_coefficient;
}

}  // namespace sph
