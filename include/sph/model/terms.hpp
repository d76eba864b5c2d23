#pragma once
// The force terms of model.md (steps 3 to 5), one evaluator each. A pair term adds one pair's
// contributions to a sum of its own for each particle of the pair and turns a particle's sum into
// a force at the end; a body term acts on one particle. The generic loop in pair_loop.cpp runs a
// scene's terms over the step's interacting pairs (pair_list.hpp).
//
// An evaluator has:
//   static constexpr Term kind;        which word of the `terms` key it is (names.hpp), if any
//   static constexpr unsigned bit;     its bit in the mask that chooses a loop (Terms::bits, then beyond)
//   static constexpr bool pairwise;    whether it needs the pairs
//   explicit Evaluator(const TermContext&);
//   struct Sum;                        what it accumulates over j (pair terms; empty for body terms)
//   Own own(i, fields) const;          what it reads of a particle once, for the pairs it is in
//   void add(Sum& on_i, Sum& on_j, const Own& i, const Own& j, const PairGeometry&) const;  pair terms
//   void apply(const Sum&, const Own&, rho_i, i, Force&) const;          the force on i
//   static constexpr bool changes_density;  if present: it adds to Force::density, which the loop writes
// `add` must give particle j exactly what a sum over j's own neighbours would add for i: the
// pair's geometry seen from j is (-dx, -dy), whose products are the negated products, bit for bit.
// Forces are added in the order of the model's list (pair_loop.cpp), whatever order the scene lists them in.

#include <cstdint>

#include "sph/data/scene.hpp"
#include "sph/model/kernels.hpp"

namespace sph {

/// What every evaluator is built from.
struct TermContext {
    const Scene& scene;
    const ModelParams& params;
    const Kernels& kernels;
};

/// The arrays the terms read, one value per particle in the grid's order.
struct PairFields {
    const double* __restrict x;
    const double* __restrict y;
    const double* __restrict vx;  ///< the velocities the viscous term uses (see Accelerations::compute)
    const double* __restrict vy;
    const double* __restrict p;
    const double* __restrict rho;
    const double* __restrict volume;  ///< m / rho
    const double* __restrict pressure_term;  ///< m p / rho^2, for the consistent model's pressure force
    double mass;                             ///< of every particle [kg per m of depth]
};

/// One interacting pair (i, j), i < j, r < h: r_ij = x_i - x_j = (dx, dy), r^2 and q = r / h.
struct PairGeometry {
    double dx, dy, r2, q;
};

/// The sum of a pair term that adds a vector per pair.
struct VectorSum {
    double x = 0.0, y = 0.0;
};
/// What the viscous terms read of a particle: its velocity and volume.
struct VelocityAndVolume {
    double vx, vy, volume;
};
inline VelocityAndVolume velocity_and_volume(std::uint32_t i, const PairFields& f) {
    return {f.vx[i], f.vy[i], f.volume[i]};
}

/// A force density on one particle [N/m^3]: a_i = force / rho_i; and the rate its density changes
/// by beyond the kernel sum's own change [kg/m^3/s] (the delta-SPH diffusion's, consistent_terms.hpp).
struct Force {
    double x = 0.0, y = 0.0;
    double density = 0.0;
};

/// Step 3: F^p_i = -sum_j (m / rho_j) (p_i + p_j) / 2 grad phi_p(r_ij).
class PressureForce {
public:
    static constexpr Term kind = Term::pressure;
    static constexpr unsigned bit = static_cast<unsigned>(kind);  ///< its place in the loop's choice
    static constexpr bool pairwise = true;
    explicit PressureForce(const TermContext& context) : scale_(pressure_scale(context.kernels)) {}

    struct Sum {
        double x = 0.0, y = 0.0;
    };
    struct Own {
        double p, volume;
    };
    Own own(std::uint32_t i, const PairFields& f) const { return {f.p[i], f.volume[i]}; }
    void add(Sum& on_i, Sum& on_j, const Own& i, const Own& j, const PairGeometry& g) const {
        // Coincident particles (r = 0) have no direction: they add nothing (model.md step 3).
        const PairFactors s = pressure_pairs(g.r2 > 0.0, g.q, i.volume, j.volume, i.p, j.p);
        on_i.x += s.on_i * g.dx;
        on_i.y += s.on_i * g.dy;
        on_j.x -= s.on_j * g.dx;
        on_j.y -= s.on_j * g.dy;
    }
    void apply(const Sum& sum, const Own&, double, std::uint32_t, Force& force) const {
        force.x += scale_ * sum.x;
        force.y += scale_ * sum.y;
    }

private:
    double scale_;
};

/// Step 4: F^v_i = -mu sum_j (m / rho_j) v_ij lap phi_v(r_ij).
class ViscousForce {
public:
    static constexpr Term kind = Term::viscosity;
    static constexpr unsigned bit = static_cast<unsigned>(kind);  ///< its place in the loop's choice
    static constexpr bool pairwise = true;
    explicit ViscousForce(const TermContext& context) : scale_(viscous_scale(context.kernels, context.params.mu)) {}

    using Sum = VectorSum;
    using Own = VelocityAndVolume;
    Own own(std::uint32_t i, const PairFields& f) const { return velocity_and_volume(i, f); }
    void add(Sum& on_i, Sum& on_j, const Own& i, const Own& j, const PairGeometry& g) const {
        // Well defined at r = 0: coincident particles interact.
        const PairFactors s = viscous_pairs(g.q, i.volume, j.volume);
        const double dvx = i.vx - j.vx, dvy = i.vy - j.vy;
        on_i.x += s.on_i * dvx;
        on_i.y += s.on_i * dvy;
        on_j.x -= s.on_j * dvx;
        on_j.y -= s.on_j * dvy;
    }
    void apply(const Sum& sum, const Own&, double, std::uint32_t, Force& force) const {
        force.x += scale_ * sum.x;
        force.y += scale_ * sum.y;
    }

private:
    double scale_;
};

/// Step 5: F^g_i = (0, -rho_i g), a body force.
class GravityForce {
public:
    static constexpr Term kind = Term::gravity;
    static constexpr unsigned bit = static_cast<unsigned>(kind);  ///< its place in the loop's choice
    static constexpr bool pairwise = false;
    explicit GravityForce(const TermContext& context) : g_(context.params.g) {}

    struct Sum {};
    struct Own {};
    Own own(std::uint32_t, const PairFields&) const { return {}; }
    void apply(const Sum&, const Own&, double rho, std::uint32_t, Force& force) const { force.y += -rho * g_; }

private:
    double g_;
};

}  // namespace sph
