#include "sph/forces.hpp"

#include <cmath>

namespace sph {
namespace {

// Both passes below walk the cells with plain loops rather than through a shared visitor taking a
// lambda: with the lambda, GCC 12 kept the array pointers in memory and the force pass ran twice
// as slow (BM_Forces, 5.4 ms against 10.5 ms).

// One pass over all pairs for the pair terms chosen at compile time, then step 6 with gravity.
// Candidates outside the support add exact zeros, which leave a sum's bits unchanged: the result
// is the same as visiting only the interacting pairs, in the same order.
template <bool with_pressure, bool with_viscosity>
void pair_loop(Particles& particles, const CellGrid& grid, const Kernels& kernels, const std::vector<double>& volume,
               const double* __restrict vx, const double* __restrict vy, double mu, double g) {
    const double* __restrict x = particles.x.data();
    const double* __restrict y = particles.y.data();
    const double* __restrict p = particles.p.data();
    const double* __restrict rho = particles.rho.data();
    const double* __restrict vol = volume.data();
    double* __restrict ax = particles.ax.data();
    double* __restrict ay = particles.ay.data();
    const double h2 = kernels.h2, inverse_h = kernels.inverse_h;
    const double p_scale = pressure_scale(kernels), v_scale = viscous_scale(kernels, mu);
    for (int row = 0; row < grid.rows(); ++row) {
        for (int column = 0; column < grid.columns(); ++column) {
            const IndexRange cell = grid.cell(column, row);
            if (cell.begin == cell.end) continue;
            const Neighbourhood around = grid.neighbourhood(column, row);
            for (std::uint32_t i = cell.begin; i < cell.end; ++i) {
                const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], pi = p[i];
                double fpx = 0.0, fpy = 0.0, fvx = 0.0, fvy = 0.0;
                for (int k = 0; k < around.count; ++k) {
                    const std::uint32_t end = around.rows[k].end;
                    for (std::uint32_t j = around.rows[k].begin; j < end; ++j) {
                        const double dx = xi - x[j];
                        const double dy = yi - y[j];
                        const double r2 = dx * dx + dy * dy;
                        const bool in_support = (r2 < h2) & (j != i);
                        const double q = std::sqrt(r2) * inverse_h;
                        if constexpr (with_pressure) {
                            const double s = pressure_pair(in_support & (r2 > 0.0), q, vol[j], pi, p[j]);
                            fpx += s * dx;
                            fpy += s * dy;
                        }
                        if constexpr (with_viscosity) {
                            const double s = viscous_pair(in_support, q, vol[j]);
                            fvx += s * (vxi - vx[j]);
                            fvy += s * (vyi - vy[j]);
                        }
                    }
                }
                ax[i] = (p_scale * fpx + v_scale * fvx) / rho[i];
                ay[i] = (p_scale * fpy + v_scale * fvy - rho[i] * g) / rho[i];
            }
        }
    }
}

}  // namespace

void compute_density(Particles& particles, const CellGrid& grid, const Kernels& kernels, double mass) {
    const double* __restrict x = particles.x.data();
    const double* __restrict y = particles.y.data();
    double* __restrict rho = particles.rho.data();
    const double scale = mass * kernels.density_coefficient;
    for (int row = 0; row < grid.rows(); ++row) {
        for (int column = 0; column < grid.columns(); ++column) {
            const IndexRange cell = grid.cell(column, row);
            if (cell.begin == cell.end) continue;
            const Neighbourhood around = grid.neighbourhood(column, row);
            for (std::uint32_t i = cell.begin; i < cell.end; ++i) {
                const double xi = x[i], yi = y[i];
                double sum = 0.0;
                for (int k = 0; k < around.count; ++k) {
                    const std::uint32_t end = around.rows[k].end;
                    for (std::uint32_t j = around.rows[k].begin; j < end; ++j) {
                        const double dx = xi - x[j];
                        const double dy = yi - y[j];
                        sum += kernels.density_shape(dx * dx + dy * dy);
                    }
                }
                rho[i] = scale * sum;
            }
        }
    }
}

void compute_pressure(Particles& particles, double k, double rho0, double mass, std::vector<double>& volume) {
    const std::size_t n = particles.size();
    volume.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        particles.p[i] = pressure_of(particles.rho[i], k, rho0);
        volume[i] = mass / particles.rho[i];
    }
}

Accelerations::Accelerations(const ModelParams& params, const Terms& terms)
    : pair_loop_(nullptr), mu_(params.mu), g_(terms.gravity ? params.g : 0.0) {
    if (terms.pressure && terms.viscosity)
        pair_loop_ = pair_loop<true, true>;
    else if (terms.pressure)
        pair_loop_ = pair_loop<true, false>;
    else if (terms.viscosity)
        pair_loop_ = pair_loop<false, true>;
}

void Accelerations::compute(Particles& particles, const CellGrid& grid, const Kernels& kernels,
                            const std::vector<double>& volume, const double* viscous_vx,
                            const double* viscous_vy) const {
    if (pair_loop_) {
        pair_loop_(particles, grid, kernels, volume, viscous_vx, viscous_vy, mu_, g_);
        return;
    }
    // No pair term: only gravity, (0, -rho g) / rho.
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double rho = particles.rho[i];
        particles.ax[i] = 0.0;
        particles.ay[i] = -rho * g_ / rho;
    }
}

}  // namespace sph
