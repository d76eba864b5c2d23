#pragma once
// The force terms of the consistent model (consistent_model.hpp), evaluators of the generic pair
// loop (pair_loop.cpp) with the interface terms.hpp describes. Each pair's contribution to j is
// the exact negation of its contribution to i (up to the factors of j's own), so momentum is
// conserved pair by pair. q is r / H, H the kernel's support; grad_i W = -C (1 - q)^3 r_ij with
// C = 140 / (pi H^4), and the terms fold C in once, at the end.

#include <cstdint>

#include "sph/model/consistent_model.hpp"
#include "sph/model/terms.hpp"

namespace sph {

/// The symmetric pressure force (Monaghan 1992, eq. 3.3), the gradient of the elastic energy
/// m sum_i e(rho_i) of the summation density: a_i = -sum_j m (p_i / rho_i^2 + p_j / rho_j^2) grad_i W.
/// It reads m p / rho^2 per particle (PairFields::pressure_term).
class SymmetricPressureForce {
public:
    static constexpr Term kind = Term::pressure;
    static constexpr unsigned bit = static_cast<unsigned>(kind);
    static constexpr bool pairwise = true;
    explicit SymmetricPressureForce(const TermContext& context) : scale_(WendlandKernel(context.kernels.h).gradient_coefficient) {}

    using Sum = VectorSum;
    struct Own {
        double pressure_term;
    };
    Own own(std::uint32_t i, const PairFields& f) const { return {f.pressure_term[i]}; }
    void add(Sum& on_i, Sum& on_j, const Own& i, const Own& j, const PairGeometry& g) const {
        const double s = (i.pressure_term + j.pressure_term) * WendlandKernel::gradient_shape(g.q);
        on_i.x += s * g.dx;
        on_i.y += s * g.dy;
        on_j.x -= s * g.dx;
        on_j.y -= s * g.dy;
    }
    void apply(const Sum& sum, const Own&, double rho, std::uint32_t, Force& force) const {
        force.x += rho * (scale_ * sum.x);
        force.y += rho * (scale_ * sum.y);
    }

private:
    double scale_;
};

/// Monaghan's artificial viscosity (Monaghan 1992, eq. 4.1, with its beta term 0): for
/// approaching particles, Pi_ij = -alpha c0 mu_ij / rho_ij with mu_ij = l v_ij . r_ij / (r^2 +
/// 0.01 l^2), l the smoothing length and rho_ij the mean density; a_i = -sum_j m Pi_ij grad_i W.
/// It damps the acoustic noise of the weakly compressible fluid; alpha = 0 does not construct it.
class ArtificialViscosity {
public:
    static constexpr unsigned bit = term_count;  // not a word of `terms`: set by the scene's alpha
    static constexpr bool pairwise = true;
    explicit ArtificialViscosity(const TermContext& context)
        : smoothing_(0.5 * context.kernels.h),
          softening_(0.01 * smoothing_ * smoothing_),
          strength_(2.0 * context.scene.consistent.alpha * resolved_sound_speed(context.scene) * smoothing_),
          scale_(WendlandKernel(context.kernels.h).gradient_coefficient) {}

    using Sum = VectorSum;
    struct Own {
        double vx, vy, rho, mass;
    };
    Own own(std::uint32_t i, const PairFields& f) const { return {f.vx[i], f.vy[i], f.rho[i], f.mass}; }
    void add(Sum& on_i, Sum& on_j, const Own& i, const Own& j, const PairGeometry& g) const {
        const double approach = (i.vx - j.vx) * g.dx + (i.vy - j.vy) * g.dy;
        // m Pi_ij (1 - q)^3 without m and C; only approaching pairs (v_ij . r_ij < 0) are damped.
        const double pi = -strength_ * approach / ((g.r2 + softening_) * (i.rho + j.rho));
        const double s = keep_if(approach < 0.0, pi * WendlandKernel::gradient_shape(g.q));
        on_i.x += s * g.dx;
        on_i.y += s * g.dy;
        on_j.x -= s * g.dx;
        on_j.y -= s * g.dy;
    }
    void apply(const Sum& sum, const Own& i, double rho, std::uint32_t, Force& force) const {
        force.x += rho * (i.mass * scale_ * sum.x);
        force.y += rho * (i.mass * scale_ * sum.y);
    }

private:
    double smoothing_, softening_, strength_, scale_;
};

/// The delta-SPH density diffusion (Molteni & Colagrossi 2009, "A simple procedure to improve the
/// pressure evaluation in hydrodynamic context using the SPH", Comput. Phys. Commun. 180, 861-872,
/// eq. 9): drho_i/dt gains delta l c0 sum_j psi_ij . grad_i W V_j with psi_ij = 2 (rho_j - rho_i)
/// r_ji / (r^2 + 0.01 l^2), l the smoothing length. With grad_i W = -C (1 - q)^3 r_ij that is
/// 2 delta l c0 C sum_j (rho_j - rho_i) (1 - q)^3 r^2 / (r^2 + 0.01 l^2) V_j: a diffusion of the
/// density that damps the acoustic noise of the continuity equation's pressure and conserves mass.
/// Under gravity the difference is taken from the hydrostatic one (Fourtakas, Dominguez, Vacondio
/// & Rogers 2019, Comput. Fluids 190, 346-361, eq. 8): rho g (y_i - y_j) / c^2, with Tait's local
/// sound speed c, the density difference of a column at rest. Without it the particles of a free
/// surface, whose neighbours all lie below and are denser, gain density a resting tank has not
/// (measured: its deepest rows' pressure 10 % low after 2 s); with c0 in place of c, its rows stray
/// from rho0 g (H - y) by up to 1.0 % of rho0 g H, high below mid-depth and low above, where the
/// local c leaves 0.55 % (tests/test_boundary_particles.cpp).
class DensityDiffusion {
public:
    static constexpr unsigned bit = term_count + 1;  // not a word of `terms`: set by the scene's delta
    static constexpr bool pairwise = true;
    static constexpr bool changes_density = true;
    explicit DensityDiffusion(const TermContext& context) : DensityDiffusion(context, resolved_sound_speed(context.scene)) {}

    struct Sum {
        double value = 0.0;
    };
    struct Own {
        double rho, volume;
        double hydrostatic;  ///< -(d rho / dy) / g of a column at rest at this density: rho / c^2
    };
    Own own(std::uint32_t i, const PairFields& f) const {
        // Tait's c^2 = c0^2 (rho / rho0)^6, so rho / c^2 = (rho0 / c0^2) (rho / rho0)^-5.
        const double x = f.rho[i] * inverse_rho0_, x2 = x * x;
        return {f.rho[i], f.volume[i], hydrostatic_ / (x2 * x2 * x)};
    }
    void add(Sum& on_i, Sum& on_j, const Own& i, const Own& j, const PairGeometry& g) const {
        const double shape = WendlandKernel::gradient_shape(g.q) * g.r2 / (g.r2 + softening_);
        // The hydrostatic difference over dy, with the pair's mean of rho g / c^2 (the trapezoidal
        // rule); j's is the exact negation: dy and the density difference change sign.
        const double difference = (j.rho - i.rho - 0.5 * (i.hydrostatic + j.hydrostatic) * g.dy) * shape;
        on_i.value += difference * j.volume;
        on_j.value -= difference * i.volume;
    }
    void apply(const Sum& sum, const Own&, double, std::uint32_t, Force& force) const {
        force.density += scale_ * sum.value;
    }

private:
    DensityDiffusion(const TermContext& context, double c0)
        : softening_(0.01 * 0.25 * context.kernels.h * context.kernels.h),
          hydrostatic_(context.scene.terms.has(Term::gravity) ? context.params.rho0 * context.params.g / (c0 * c0) : 0.0),
          inverse_rho0_(1.0 / context.params.rho0),
          scale_(2.0 * context.scene.consistent.delta * 0.5 * context.kernels.h * c0 *
                 WendlandKernel(context.kernels.h).gradient_coefficient) {}

    double softening_, hydrostatic_, inverse_rho0_, scale_;
};

/// The laminar viscosity of the physical mu (Morris, Fox & Zhu 1997, eq. 8):
/// a_i = sum_j m (mu_i + mu_j) r_ij . grad_i W / (rho_i rho_j (r^2 + 0.01 l^2)) v_ij, which with
/// a constant mu is the force density -2 mu sum_j (m / rho_j) C (1 - q)^3 r^2 / (r^2 + 0.01 l^2) v_ij.
class LaminarViscosity {
public:
    static constexpr Term kind = Term::viscosity;
    static constexpr unsigned bit = static_cast<unsigned>(kind);
    static constexpr bool pairwise = true;
    explicit LaminarViscosity(const TermContext& context)
        : softening_(0.01 * 0.25 * context.kernels.h * context.kernels.h),
          scale_(-2.0 * context.params.mu * WendlandKernel(context.kernels.h).gradient_coefficient) {}

    using Sum = VectorSum;
    using Own = VelocityAndVolume;
    Own own(std::uint32_t i, const PairFields& f) const { return velocity_and_volume(i, f); }
    void add(Sum& on_i, Sum& on_j, const Own& i, const Own& j, const PairGeometry& g) const {
        const double shape = WendlandKernel::gradient_shape(g.q) * g.r2 / (g.r2 + softening_);
        const double dvx = i.vx - j.vx, dvy = i.vy - j.vy;
        const double on_i_factor = j.volume * shape, on_j_factor = i.volume * shape;
        on_i.x += on_i_factor * dvx;
        on_i.y += on_i_factor * dvy;
        on_j.x -= on_j_factor * dvx;
        on_j.y -= on_j_factor * dvy;
    }
    void apply(const Sum& sum, const Own&, double, std::uint32_t, Force& force) const {
        force.x += scale_ * sum.x;
        force.y += scale_ * sum.y;
    }

private:
    double softening_, scale_;
};

}  // namespace sph
