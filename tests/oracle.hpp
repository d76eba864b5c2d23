#pragma once
// Brute-force all-pairs evaluation of model.md steps 1 to 6, written straight from the formulas:
// the independent truth the cell-grid loops are tested against; and a whole run built on it (mass
// rescaling, leap-frog, clamp walls, energies), the truth the grid code's runs are held to
// (tests/data/oracle_energies.txt). Nothing here comes from src/ but the initial positions and the
// scene, which have tests of their own. Test code only.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/model/initial_conditions.hpp"

namespace sph::oracle {

struct State {
    std::vector<double> rho, p, ax, ay;
};

/// Step 1 alone: rho_i = sum_j m phi_d(r_ij), j = i included.
inline std::vector<double> densities(const Particles& particles, double h, double mass) {
    const std::size_t n = particles.size();
    const double pi = std::numbers::pi;
    std::vector<double> rho(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            const double q = std::hypot(particles.x[i] - particles.x[j], particles.y[i] - particles.y[j]) / h;
            if (q < 1) rho[i] += mass * 4.0 / (pi * h * h) * std::pow(1.0 - q * q, 3);
        }
    }
    return rho;
}

inline State evaluate(const Particles& particles, const ModelParams& params, const Terms& terms, double mass) {
    const std::size_t n = particles.size();
    const double h = params.h, pi = std::numbers::pi;
    State s;
    s.rho = densities(particles, h, mass);
    s.p.assign(n, 0.0);
    s.ax.assign(n, 0.0);
    s.ay.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) s.p[i] = params.k * (s.rho[i] - params.rho0);
    for (std::size_t i = 0; i < n; ++i) {
        double fx = 0.0, fy = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
            if (j == i) continue;
            const double rx = particles.x[i] - particles.x[j], ry = particles.y[i] - particles.y[j];
            const double r = std::hypot(rx, ry), q = r / h;
            if (q >= 1) continue;
            if (terms.has(Term::pressure) && r > 0) {
                const double grad = -30.0 / (pi * h * h * h) * std::pow(1.0 - q, 2) / q;
                fx -= mass / s.rho[j] * (s.p[i] + s.p[j]) / 2.0 * grad * rx;
                fy -= mass / s.rho[j] * (s.p[i] + s.p[j]) / 2.0 * grad * ry;
            }
            if (terms.has(Term::viscosity)) {
                const double lap = 40.0 / (pi * h * h * h * h) * (1.0 - q);
                fx -= params.mu * mass / s.rho[j] * (particles.vx[i] - particles.vx[j]) * lap;
                fy -= params.mu * mass / s.rho[j] * (particles.vy[i] - particles.vy[j]) * lap;
            }
        }
        const double gravity = terms.has(Term::gravity) ? -s.rho[i] * params.g : 0.0;
        s.ax[i] = fx / s.rho[i];
        s.ay[i] = (fy + gravity) / s.rho[i];
    }
    return s;
}

/// Pairs (i, j), i != j, closer than h, found by checking every pair.
inline std::vector<std::vector<std::size_t>> neighbours(const Particles& particles, double h) {
    const std::size_t n = particles.size();
    std::vector<std::vector<std::size_t>> result(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            const double dx = particles.x[i] - particles.x[j], dy = particles.y[i] - particles.y[j];
            if (j != i && dx * dx + dy * dy < h * h) result[i].push_back(j);
        }
    }
    return result;
}

struct Energies {
    double kinetic, potential, total;  ///< [J per m of depth]
};

/// A run of model.md with the all-pairs evaluation, particles kept in id order: mass rescaling,
/// then per step evaluate(), the leap-frog with the half first kick and the clamp walls. The sums
/// over all particles (for the mass and the energies) are taken in id order in long double, so
/// that they add no round-off of their own at the 17th digit; the sums over j in evaluate() are in
/// double, in id order. About N^2 pair evaluations twice a step: fine for a thousand particles
/// and a thousand steps, not for whole runs.
class Run {
public:
    explicit Run(const Scene& scene)
        : params_(scene.params), terms_(scene.terms), box_(scene.box), walls_(scene.walls) {
        // The oracle knows model.md's default scheme only; anything else would be compared with
        // something it is not.
        if (scene.walls == WallMode::approach) {
            throw std::invalid_argument("oracle::Run: approach walls are not modelled");
        }
        if (scene.stepping.mode != DtMode::fixed || scene.stepping.scheme != Scheme::coursework) {
            throw std::invalid_argument("oracle::Run: only fixed steps of the coursework scheme are modelled");
        }
        const auto points = initial_positions(scene);
        const std::size_t n = points.size();
        particles_.x.resize(n);
        particles_.y.resize(n);
        particles_.vx.assign(n, scene.particles.velocity[0]);
        particles_.vy.assign(n, scene.particles.velocity[1]);
        particles_.id.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            particles_.x[i] = points[i][0];
            particles_.y[i] = points[i][1];
            particles_.id[i] = static_cast<std::int64_t>(i);
        }
        // "Before the first step": densities with m = 1, then m = N rho0 / sum_i rho_i. The
        // densities and pressures "again with the new m" are those the first step evaluates.
        const std::vector<double> unit = densities(particles_, params_.h, 1.0);
        long double sum = 0.0L;
        for (const double rho : unit) sum += rho;
        mass_ = static_cast<double>(static_cast<long double>(n) * params_.rho0 / sum);
    }

    /// Steps 1 to 8 of model.md, once.
    void step() {
        const State s = evaluate(particles_, params_, terms_, mass_);
        const double dt = params_.dt, kick = steps_ == 0 ? dt / 2 : dt;
        for (std::size_t i = 0; i < particles_.size(); ++i) {
            particles_.vx[i] += s.ax[i] * kick;
            particles_.vy[i] += s.ay[i] * kick;
            particles_.x[i] += particles_.vx[i] * dt;
            particles_.y[i] += particles_.vy[i] * dt;
            if (walls_ == WallMode::clamp) {
                wall(particles_.x[i], particles_.vx[i], box_.x0, box_.x1);
                wall(particles_.y[i], particles_.vy[i], box_.y0, box_.y1);
            }
        }
        ++steps_;
    }

    long steps_done() const { return steps_; }
    double time() const { return static_cast<double>(steps_) * params_.dt; }
    double mass() const { return mass_; }
    /// Positions and velocities after the last step, in id order (the other fields are unused).
    const Particles& particles() const { return particles_; }

    /// E_k = 1/2 m sum |v|^2 (half-step velocities), E_p = m g sum y, E_t = E_k + E_p.
    Energies energies() const {
        long double v2 = 0.0L, y = 0.0L;
        for (std::size_t i = 0; i < particles_.size(); ++i) {
            v2 += static_cast<long double>(particles_.vx[i]) * particles_.vx[i] +
                  static_cast<long double>(particles_.vy[i]) * particles_.vy[i];
            y += particles_.y[i];
        }
        const long double kinetic = 0.5L * mass_ * v2, potential = static_cast<long double>(mass_) * params_.g * y;
        return {static_cast<double>(kinetic), static_cast<double>(potential), static_cast<double>(kinetic + potential)};
    }

private:
    // Step 8 for one axis: the wall lines are h inside the box's sides; strict inequalities.
    void wall(double& x, double& u, double lo, double hi) const {
        if (x < lo + params_.h) {
            x = lo + params_.h;
            u = -params_.e * u;
        }
        if (x > hi - params_.h) {
            x = hi - params_.h;
            u = -params_.e * u;
        }
    }

    ModelParams params_;
    Terms terms_;
    Domain box_;
    WallMode walls_;
    Particles particles_;
    double mass_ = 1.0;
    long steps_ = 0;
};

}  // namespace sph::oracle
