#pragma once
// Brute-force all-pairs evaluation of model.md steps 1 to 6, written straight from the formulas:
// the independent truth the cell-grid loops are tested against. Test code only.

#include <cmath>
#include <numbers>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"

namespace sph::oracle {

struct State {
    std::vector<double> rho, p, ax, ay;
};

inline State evaluate(const Particles& particles, const ModelParams& params, const Terms& terms, double mass) {
    const std::size_t n = particles.size();
    const double h = params.h, pi = std::numbers::pi;
    State s;
    s.rho.assign(n, 0.0);
    s.p.assign(n, 0.0);
    s.ax.assign(n, 0.0);
    s.ay.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            const double q = std::hypot(particles.x[i] - particles.x[j], particles.y[i] - particles.y[j]) / h;
            if (q < 1) s.rho[i] += mass * 4.0 / (pi * h * h) * std::pow(1.0 - q * q, 3);
        }
        s.p[i] = params.k * (s.rho[i] - params.rho0);
    }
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

}  // namespace sph::oracle
