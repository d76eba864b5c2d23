#include "sph/model/density.hpp"

namespace sph {

void compute_density(Particles& particles, const CellGrid& grid, const Kernels& kernels, double mass) {
    const double* __restrict x = particles.x.data();
    const double* __restrict y = particles.y.data();
    double* __restrict rho = particles.rho.data();
    const double scale = mass * kernels.density_coefficient;
    for (const Cell& cell : grid.cells()) {
        const Neighbourhood around = cell.around;
        for (std::uint32_t i = cell.particles.begin; i < cell.particles.end; ++i) {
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

void compute_pressure(Particles& particles, double k, double rho0, double mass, std::vector<double>& volume) {
    const std::size_t n = particles.size();
    volume.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        particles.p[i] = pressure_of(particles.rho[i], k, rho0);
        volume[i] = mass / particles.rho[i];
    }
}

}  // namespace sph
