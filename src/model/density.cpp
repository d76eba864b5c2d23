#include "sph/model/density.hpp"

#include <algorithm>

namespace sph {

void compute_density(Particles& particles, const CellGrid& grid, const Kernels& kernels, double mass, PairList& pairs) {
    const std::size_t n = particles.size();
    const double* __restrict x = particles.x.data();
    const double* __restrict y = particles.y.data();
    double* __restrict rho = particles.rho.data();
    const double scale = mass * kernels.density_coefficient;
    const double h2 = kernels.h2;
    const double self = kernels.density_shape(0.0);
    // rho[j] holds the partial sum of j's neighbours below it until j's own turn (pair_list.hpp).
    std::fill(rho, rho + n, 0.0);
    pairs.first.resize(n + 1);
    std::size_t count = 0;
    for (const Cell& cell : grid.cells()) {
        // The candidates after a particle i of the cell: in its own row from i + 1, the whole row above.
        const IndexRange own_row = cell.around.own_row, row_above = cell.around.row_above;
        // Room for every candidate of every particle of the cell, at most.
        const std::size_t candidates = (own_row.end - own_row.begin) + (row_above.end - row_above.begin);
        const std::size_t room = count + candidates * (cell.particles.end - cell.particles.begin);
        if (pairs.partner.size() < room) pairs.partner.resize(2 * room);
        std::uint32_t* __restrict partner = pairs.partner.data();
        for (std::uint32_t i = cell.particles.begin; i < cell.particles.end; ++i) {
            pairs.first[i] = count;
            const double xi = x[i], yi = y[i];
            double sum = rho[i] + self;
            const auto visit = [&](std::uint32_t j) {
                const double dx = xi - x[j];
                const double dy = yi - y[j];
                const double r2 = dx * dx + dy * dy;
                const double shape = kernels.density_shape(r2);
                sum += shape;
                rho[j] += shape;
                // Every candidate is written; only those in the support advance the count.
                partner[count] = j;
                count += r2 < h2;
            };
            for (std::uint32_t j = i + 1; j < own_row.end; ++j) visit(j);
            for (std::uint32_t j = row_above.begin; j < row_above.end; ++j) visit(j);
            rho[i] = scale * sum;
        }
    }
    pairs.first[n] = count;
}

void compute_pressure(Particles& particles, double k, double rho0, double mass, std::vector<double>& volume) {
    const std::size_t n = particles.size();
    volume.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        particles.p[i] = pressure_of(particles.rho[i], k, rho0);
        volume[i] = mass / particles.rho[i];
    }
}

}  // namespace sph
