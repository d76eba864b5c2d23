#include "sph/model/density.hpp"

#include <algorithm>
#include <type_traits>

namespace sph {
namespace {

// r^2 from (xi, yi) to a particle at (xj, yj), or to two (lanes.hpp): the one expression of the
// pass, since the band before's pairs must get the bits their own visit would give.
template <typename Value>
Value distance2(double xi, double yi, Value xj, Value yj) {
    const Value dx = xi - xj;
    const Value dy = yi - yj;
    return dx * dx + dy * dy;
}

// The particles of one band (row_bands.hpp), each visiting its candidates after it, with the
// kernel of either model (Kernels or WendlandKernel: density_shape, h2, density_coefficient).
template <typename Kernel>
void band_density(Particles& particles, const std::vector<Cell>& cells, const Kernel& kernels, double mass,
                  const RowBand* below, RowBand& band) {
    const double* __restrict x = particles.x.data();
    const double* __restrict y = particles.y.data();
    double* __restrict rho = particles.rho.data();
    const double scale = mass * kernels.density_coefficient;
    const double h2 = kernels.h2;
    const double self = kernels.density_shape(0.0);
    // rho[j] holds the partial sum of j's neighbours below it until j's own turn (pair_list.hpp).
    std::fill(rho + band.slots.begin, rho + band.slots.end, 0.0);
    // Those below it in the band before: the candidates above that band's last row.
    if (below) {
        for (std::uint32_t c = below->last_row_cell; c < below->end_cell; ++c) {
            const Cell& cell = cells[c];
            const IndexRange row_above = cell.around.row_above;
            for (std::uint32_t i = cell.particles.begin; i < cell.particles.end; ++i) {
                for (std::uint32_t j = row_above.begin; j < row_above.end; ++j)
                    rho[j] += kernels.density_shape(distance2(x[i], y[i], x[j], y[j]));
            }
        }
    }
    PairList& pairs = band.pairs;
    pairs.first.resize(band.slots.end - band.slots.begin + 1);
    std::size_t* first = pairs.first.data();
    const std::uint32_t base = band.slots.begin;
    // The row above the band's last row is the next band's, which adds those pairs to its own
    // particles itself: the last row's cells run a loop that lists them without adding. The count
    // goes in and out by value, so that it stays in a register.
    const auto cells_pairs = [&]<bool LastRow>(std::uint32_t from, std::uint32_t to, std::size_t count,
                                               std::bool_constant<LastRow>) {
        for (std::uint32_t c = from; c < to; ++c) {
            const Cell& cell = cells[c];
            // The candidates after a particle i of the cell: in its own row from i + 1, the whole row above.
            const IndexRange own_row = cell.around.own_row, row_above = cell.around.row_above;
            // Room for every candidate of every particle of the cell, at most.
            const std::size_t candidates = (own_row.end - own_row.begin) + (row_above.end - row_above.begin);
            const std::size_t room = count + candidates * (cell.particles.end - cell.particles.begin);
            if (pairs.partner.size() < room) pairs.partner.resize(2 * room);
            std::uint32_t* __restrict partner = pairs.partner.data();
            for (std::uint32_t i = cell.particles.begin; i < cell.particles.end; ++i) {
                first[i - base] = count;
                const double xi = x[i], yi = y[i];
                double sum = rho[i] + self;
                // The candidates [from, to), two at a time while two are left. The shapes are added
                // to i's sum one by one in slot order, as the single visits add them.
                const auto visit = [&]<bool AddToJ>(std::uint32_t from, std::uint32_t to, std::bool_constant<AddToJ>) {
                    std::uint32_t j = from;
                    for (; j + lane_count <= to; j += lane_count) {
                        const Lanes r2 = distance2(xi, yi, load_lanes(x + j), load_lanes(y + j));
                        const Lanes shape = kernels.density_shape(r2);
                        const LaneMask inside = r2 < h2;
                        if constexpr (AddToJ) store_lanes(rho + j, load_lanes(rho + j) + shape);
                        for (std::uint32_t lane = 0; lane < lane_count; ++lane) {
                            sum += shape[lane];
                            // Every candidate is written; only those in the support advance the count.
                            partner[count] = j + lane;
                            count += inside[lane] & 1;
                        }
                    }
                    for (; j < to; ++j) {
                        const double r2 = distance2(xi, yi, x[j], y[j]);
                        const double shape = kernels.density_shape(r2);
                        sum += shape;
                        if constexpr (AddToJ) rho[j] += shape;
                        partner[count] = j;
                        count += r2 < h2;
                    }
                };
                visit(i + 1, own_row.end, std::true_type{});
                visit(row_above.begin, row_above.end, std::bool_constant<!LastRow>{});
                rho[i] = scale * sum;
            }
        }
        return count;
    };
    std::size_t count = cells_pairs(band.first_cell, band.last_row_cell, 0, std::false_type{});
    count = cells_pairs(band.last_row_cell, band.end_cell, count, std::true_type{});
    first[band.slots.end - base] = count;
}

template <typename Kernel>
void density_of_bands(Particles& particles, const CellGrid& grid, const Kernel& kernel, double mass, RowBands& bands) {
    bands.split(grid);
    bands.for_each([&](std::size_t b) {
        band_density(particles, grid.cells(), kernel, mass, b > 0 ? &bands[b - 1] : nullptr, bands[b]);
    });
}

}  // namespace

void compute_density(Particles& particles, const CellGrid& grid, const Kernels& kernels, double mass, RowBands& bands) {
    density_of_bands(particles, grid, kernels, mass, bands);
}

void compute_density(Particles& particles, const CellGrid& grid, const WendlandKernel& kernel, double mass,
                     RowBands& bands) {
    density_of_bands(particles, grid, kernel, mass, bands);
}

void compute_pressure(Particles& particles, double k, double rho0, double mass, std::vector<double>& volume,
                      const Threading& threading) {
    volume.resize(particles.size());
    // Constants by value and restricted pointers: captured by reference, the constants would be
    // loaded again after every store.
    const double* __restrict rho = particles.rho.data();
    double* __restrict p = particles.p.data();
    double* __restrict v = volume.data();
    for_shares_of(particles.size(), threading, [=](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            p[i] = pressure_of(rho[i], k, rho0);
            v[i] = mass / rho[i];
        }
    });
}

void compute_pressure(Particles& particles, const TaitEquation& equation, double mass, std::vector<double>& volume,
                      std::vector<double>& pressure_term, const Threading& threading) {
    volume.resize(particles.size());
    pressure_term.resize(particles.size());
    const double* __restrict rho = particles.rho.data();
    double* __restrict p = particles.p.data();
    double* __restrict v = volume.data();
    double* __restrict term = pressure_term.data();
    for_shares_of(particles.size(), threading, [=](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            p[i] = equation.pressure(rho[i]);
            v[i] = mass / rho[i];
            term[i] = v[i] * p[i] / rho[i];
        }
    });
}

}  // namespace sph
