#include "sph/forces.hpp"

#include <array>
#include <cmath>

namespace sph {
namespace {

// The three row ranges around a cell, in cell order: these are the candidates of every particle in it.
struct Neighbourhood {
    std::array<IndexRange, 3> rows;
    int count = 0;
};

Neighbourhood neighbourhood(const CellGrid& grid, int column, int row) {
    Neighbourhood n;
    for (int r = row - 1; r <= row + 1; ++r) {
        if (r >= 0 && r < grid.rows()) n.rows[n.count++] = grid.row_neighbours(column, r);
    }
    return n;
}

template <typename PerCell>
void for_each_occupied_cell(const CellGrid& grid, PerCell&& per_cell) {
    for (int row = 0; row < grid.rows(); ++row) {
        for (int column = 0; column < grid.columns(); ++column) {
            const IndexRange cell = grid.cell(column, row);
            if (cell.begin != cell.end) per_cell(cell, neighbourhood(grid, column, row));
        }
    }
}

// One pass over all pairs for the pair terms chosen at compile time, then step 6 with gravity.
template <bool with_pressure, bool with_viscosity>
void pair_loop(Particles& particles, const CellGrid& grid, const Kernels& kernels, const std::vector<double>& volume,
               double mu, double g) {
    const double* x = particles.x.data();
    const double* y = particles.y.data();
    const double* vx = particles.vx.data();
    const double* vy = particles.vy.data();
    const double* p = particles.p.data();
    const double* vol = volume.data();
    const double h2 = kernels.h2;
    for_each_occupied_cell(grid, [&](IndexRange cell, const Neighbourhood& around) {
        for (std::uint32_t i = cell.begin; i < cell.end; ++i) {
            double fpx = 0.0, fpy = 0.0, fvx = 0.0, fvy = 0.0;
            for (int k = 0; k < around.count; ++k) {
                for (std::uint32_t j = around.rows[k].begin; j < around.rows[k].end; ++j) {
                    const double dx = x[i] - x[j];
                    const double dy = y[i] - y[j];
                    const double r2 = dx * dx + dy * dy;
                    if (!(r2 < h2) || j == i) continue;
                    const double r = std::sqrt(r2);
                    if constexpr (with_pressure) {
                        const double s = pressure_pair(kernels, r, vol[j], p[i], p[j]);
                        fpx += s * dx;
                        fpy += s * dy;
                    }
                    if constexpr (with_viscosity) {
                        const double s = viscous_pair(kernels, r, vol[j], mu);
                        fvx += s * (vx[i] - vx[j]);
                        fvy += s * (vy[i] - vy[j]);
                    }
                }
            }
            const double rho = particles.rho[i];
            particles.ax[i] = (fpx + fvx) / rho;
            particles.ay[i] = (fpy + fvy - rho * g) / rho;
        }
    });
}

}  // namespace

void compute_density(Particles& particles, const CellGrid& grid, const Kernels& kernels, double mass) {
    const double* x = particles.x.data();
    const double* y = particles.y.data();
    const double scale = mass * kernels.density_coefficient;
    for_each_occupied_cell(grid, [&](IndexRange cell, const Neighbourhood& around) {
        for (std::uint32_t i = cell.begin; i < cell.end; ++i) {
            double sum = 0.0;
            for (int k = 0; k < around.count; ++k) {
                for (std::uint32_t j = around.rows[k].begin; j < around.rows[k].end; ++j) {
                    const double dx = x[i] - x[j];
                    const double dy = y[i] - y[j];
                    sum += kernels.density_shape(dx * dx + dy * dy);
                }
            }
            particles.rho[i] = scale * sum;
        }
    });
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
    if (terms.pressure && terms.viscosity) pair_loop_ = pair_loop<true, true>;
    else if (terms.pressure) pair_loop_ = pair_loop<true, false>;
    else if (terms.viscosity) pair_loop_ = pair_loop<false, true>;
}

void Accelerations::compute(Particles& particles, const CellGrid& grid, const Kernels& kernels,
                            const std::vector<double>& volume) const {
    if (pair_loop_) {
        pair_loop_(particles, grid, kernels, volume, mu_, g_);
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
