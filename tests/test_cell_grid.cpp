// The cell grid and the loops built on it against the all-pairs oracle, on point sets chosen to
// break a neighbour search: random, clustered, coincident, on cell borders and walls, outside the box.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "oracle.hpp"
#include "sph/data/cell_grid.hpp"
#include "sph/data/names.hpp"
#include "sph/model/density.hpp"
#include "sph/model/pair_loop.hpp"

namespace sph {
namespace {

constexpr double h = 0.01;

Particles make_particles(const std::vector<std::array<double, 2>>& points, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> speed(-1.0, 1.0);
    Particles particles;
    particles.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        // Ids in a scrambled order, so that sorting by id inside a cell is really exercised.
        particles.id[i] = static_cast<std::int64_t>((i * 7919) % points.size());
        particles.x[i] = points[i][0];
        particles.y[i] = points[i][1];
        particles.vx[i] = speed(random);
        particles.vy[i] = speed(random);
    }
    return particles;
}

std::vector<std::array<double, 2>> random_points(std::size_t n, double lo, double hi, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> u(lo, hi);
    std::vector<std::array<double, 2>> points(n);
    for (auto& p : points) p = {u(random), u(random)};
    return points;
}

struct PointSet {
    const char* name;
    std::vector<std::array<double, 2>> points;
    double h = sph::h;
};

std::vector<PointSet> point_sets() {
    std::vector<PointSet> sets;
    sets.push_back({"random", random_points(3000, 0.0, 1.0, 1)});
    sets.push_back({"clustered", random_points(600, 0.40, 0.43, 2)});
    // Coincident: groups of particles on exactly the same spot, and pairs 1e-12 apart.
    auto coincident = random_points(200, 0.2, 0.3, 3);
    for (std::size_t i = 0; i < 50; ++i) coincident.push_back(coincident[i]);
    for (std::size_t i = 50; i < 80; ++i) coincident.push_back({coincident[i][0] + 1e-12, coincident[i][1]});
    sets.push_back({"coincident", coincident});
    // On walls and on cell borders: multiples of h, exactly h apart (q = 1, outside the support).
    std::vector<std::array<double, 2>> lattice;
    for (int i = 1; i <= 99; i += 2) {
        for (int j = 1; j <= 99; j += 7) lattice.push_back({i * h, j * h});
    }
    for (int i = 0; i <= 100; i += 5) {
        lattice.push_back({0.0, i * h});
        lattice.push_back({1.0, i * h});
        lattice.push_back({h, 1.0 - h});
        lattice.push_back({1.0 - h, h});
    }
    sets.push_back({"on walls and cell borders", lattice});
    // Outside the box (walls = approach or none let particles leave): clamped into the edge cells.
    auto outside = random_points(300, -0.05, 0.05, 4);
    auto far = random_points(300, 0.97, 1.04, 5);
    outside.insert(outside.end(), far.begin(), far.end());
    sets.push_back({"outside the box", outside});
    // Two clusters at opposite corners of a box of 1e5 x 1e5 cells, and a line across many rows
    // and columns: only occupied cells are stored, and the neighbourhoods of the sparse rows are right.
    constexpr double fine = 1e-5;
    auto corners = random_points(150, 0.001, 0.001 + 6 * fine, 6);
    const auto opposite = random_points(150, 0.999 - 6 * fine, 0.999, 7);
    corners.insert(corners.end(), opposite.begin(), opposite.end());
    for (int k = 0; k < 200; ++k) corners.push_back({0.3 + k * 0.6 * fine, 0.7 - k * 0.45 * fine});
    sets.push_back({"sparse in a box of 1e10 cells", corners, fine});
    return sets;
}

std::set<std::int64_t> ids_of(const Particles& particles, const std::vector<std::size_t>& slots) {
    std::set<std::int64_t> ids;
    for (const std::size_t s : slots) ids.insert(particles.id[s]);
    return ids;
}

TEST(CellGrid, FindsExactlyTheNeighboursOfBruteForce) {
    for (const auto& set : point_sets()) {
        Particles particles = make_particles(set.points, 9);
        CellGrid grid(set.h);
        grid.bin(particles);
        const auto truth = oracle::neighbours(particles, set.h);
        // A cell's neighbourhood holds the candidates after its particles: every neighbour j > i of
        // every i is found there, which is every pair once.
        std::size_t pairs = 0;
        for (const Cell& cell : grid.cells()) {
            for (std::uint32_t i = cell.particles.begin; i < cell.particles.end; ++i) {
                std::vector<std::size_t> found, after;
                for (const IndexRange row : {cell.around.own_row, cell.around.row_above}) {
                    for (std::uint32_t j = row.begin; j < row.end; ++j) {
                        const double dx = particles.x[i] - particles.x[j], dy = particles.y[i] - particles.y[j];
                        if (j > i && dx * dx + dy * dy < set.h * set.h) found.push_back(j);
                    }
                }
                for (const std::size_t j : truth[i]) {
                    if (j > i) after.push_back(j);
                }
                EXPECT_EQ(ids_of(particles, found), ids_of(particles, after)) << set.name << ", slot " << i;
                pairs += found.size();
            }
        }
        EXPECT_GT(pairs, 0u) << set.name << " has no pairs: the test would prove nothing";
    }
}

TEST(CellGrid, OrdersParticlesByCellThenId) {
    for (const auto& set : point_sets()) {
        Particles particles = make_particles(set.points, 9);
        CellGrid grid(set.h);
        grid.bin(particles);
        ASSERT_EQ(particles.size(), set.points.size());
        // Memory follows the particles: at most one cell each, whatever the size of the box.
        EXPECT_LE(grid.cells().size(), particles.size()) << set.name;
        std::size_t seen = 0;
        const Cell* previous = nullptr;
        for (const Cell& cell : grid.cells()) {
            EXPECT_EQ(cell.particles.begin, seen) << set.name;
            EXPECT_LT(cell.particles.begin, cell.particles.end) << set.name << ": an empty cell is listed";
            if (previous != nullptr) {
                EXPECT_TRUE(previous->row < cell.row || (previous->row == cell.row && previous->column < cell.column))
                    << set.name << ": cells out of (row, column) order";
            }
            for (std::uint32_t i = cell.particles.begin; i < cell.particles.end; ++i) {
                EXPECT_EQ(grid.column_of(particles.x[i]), cell.column) << set.name;
                EXPECT_EQ(grid.row_of(particles.y[i]), cell.row) << set.name;
                if (i > cell.particles.begin) {
                    EXPECT_LT(particles.id[i - 1], particles.id[i]) << set.name;
                }
            }
            seen = cell.particles.end;
            previous = &cell;
        }
        EXPECT_EQ(seen, particles.size()) << set.name;
        // Sorting kept every particle with its own data.
        std::set<std::int64_t> ids(particles.id.begin(), particles.id.end());
        EXPECT_EQ(ids.size(), particles.size());
    }
}

bool same_cells(const std::vector<Cell>& a, const std::vector<Cell>& b) {
    const auto same = [](IndexRange r, IndexRange s) { return r.begin == s.begin && r.end == s.end; };
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [&](const Cell& c, const Cell& d) {
        return c.column == d.column && c.row == d.row && same(c.particles, d.particles) &&
               same(c.around.own_row, d.around.own_row) && same(c.around.row_above, d.around.row_above);
    });
}

TEST(CellGrid, SortsTheSameOnAnyNumberOfThreads) {
    // Shares of one particle: the per-share histograms, prefix sums and scatters against one
    // thread's counting sort, with every third particle dropped on the way in half of the runs.
    for (const auto& set : point_sets()) {
        for (const bool dropping : {false, true}) {
            const Particles initial = make_particles(set.points, 9);
            std::vector<std::uint8_t> keep(initial.size(), 1);
            for (std::size_t i = 0; i < keep.size(); i += 3) keep[i] = dropping ? 0 : 1;
            Particles one = initial;
            CellGrid one_grid(set.h);
            one_grid.bin(one, &keep);
            for (const std::size_t threads : {2u, 3u, 7u}) {
                Particles many = initial;
                CellGrid grid(set.h);
                grid.bin(many, &keep, {}, {.threads = threads, .minimum_share = 1});
                const std::string what = std::string(set.name) + (dropping ? ", dropping" : "") + ", " +
                                         std::to_string(threads) + " threads";
                EXPECT_TRUE(many.id == one.id && many.x == one.x && many.y == one.y && many.vx == one.vx &&
                            many.vy == one.vy)
                    << what;
                EXPECT_TRUE(same_cells(grid.cells(), one_grid.cells())) << what;
            }
        }
    }
}

TEST(CellGrid, APositionsCellIsClampedToTheDomainAndNaNIsInCellZero) {
    const CellGrid grid(h);  // the unit box: cells 0 to domain_columns() - 1
    const int last = grid.domain_columns() - 1;
    for (int k = 0; k <= last; ++k) {
        if ((k + 0.5) * h > 1.0) break;
        EXPECT_EQ(grid.column_of((k + 0.5) * h), k);
        EXPECT_EQ(grid.row_of((k + 0.5) * h), k);
    }
    const double infinity = std::numeric_limits<double>::infinity();
    for (const double below : {-0.0, -1e-300, -0.5 * h, -3.0, -infinity, std::nan("")}) {
        EXPECT_EQ(grid.column_of(below), 0) << below;
        EXPECT_EQ(grid.row_of(below), 0) << below;
    }
    for (const double beyond : {1.0 + 0.5 * h, 4.0, 1e300, infinity}) {
        EXPECT_EQ(grid.column_of(beyond), last) << beyond;
        EXPECT_EQ(grid.row_of(beyond), grid.domain_rows() - 1) << beyond;
    }
}

TEST(CellGrid, BinsTheSameWithNoListOfKeptSlotsAsWithOneThatKeepsEvery) {
    // With no list, the first pass takes its branch-free loop; particles with NaN and infinite
    // positions among the others.
    for (const auto& set : point_sets()) {
        Particles initial = make_particles(set.points, 11);
        initial.x[1] = std::nan("");
        initial.y[2] = std::numeric_limits<double>::infinity();
        initial.x[3] = -std::numeric_limits<double>::infinity();
        const std::vector<std::uint8_t> every(initial.size(), 1);
        for (const std::size_t threads : {1u, 3u}) {
            const Threading threading{.threads = threads, .minimum_share = 1};
            Particles listed = initial, unlisted = initial;
            CellGrid listed_grid(set.h), unlisted_grid(set.h);
            listed_grid.bin(listed, &every, {}, threading);
            unlisted_grid.bin(unlisted, nullptr, {}, threading);
            EXPECT_EQ(unlisted.id, listed.id) << set.name << ", " << threads << " threads";
            EXPECT_TRUE(same_cells(unlisted_grid.cells(), listed_grid.cells())) << set.name;
        }
    }
}

TEST(CellGrid, BinningIntoTheArraysOfTheStateBeforeLeavesThatStateThere) {
    // One rank keeps its step's starting state as the binning leaves it: binned through `before`'s
    // arrays, the particles and the cells are those of binning through the scratch buffers, on
    // one thread and on shares of one particle, and `before` holds the fields it was given, in
    // their order; what the binning did not carry there is left as it was.
    for (const auto& set : point_sets()) {
        Particles initial = make_particles(set.points, 9);
        for (std::size_t i = 0; i < initial.size(); ++i) {
            initial.ax[i] = 3.0 * static_cast<double>(i), initial.ay[i] = -initial.ax[i];
        }
        const Carried carried{.density_and_pressure = false, .accelerations = true};
        Particles through_scratch = initial;
        CellGrid scratch_grid(set.h);
        scratch_grid.bin(through_scratch, nullptr, carried);
        for (const std::size_t threads : {1u, 3u}) {
            Particles particles = initial, before;
            before.rho.assign(2, 7.0);
            CellGrid grid(set.h);
            grid.bin(particles, nullptr, carried, {.threads = threads, .minimum_share = 1}, &before);
            const std::string what = std::string(set.name) + ", " + std::to_string(threads) + " threads";
            EXPECT_TRUE(particles.id == through_scratch.id && particles.x == through_scratch.x &&
                        particles.y == through_scratch.y && particles.vx == through_scratch.vx &&
                        particles.vy == through_scratch.vy && particles.ax == through_scratch.ax &&
                        particles.ay == through_scratch.ay)
                << what;
            EXPECT_TRUE(same_cells(grid.cells(), scratch_grid.cells())) << what;
            EXPECT_TRUE(before.id == initial.id && before.x == initial.x && before.y == initial.y &&
                        before.vx == initial.vx && before.vy == initial.vy && before.ax == initial.ax &&
                        before.ay == initial.ay)
                << what;
            EXPECT_EQ(before.rho, std::vector<double>(2, 7.0)) << what;
            EXPECT_EQ(particles.rho.size(), particles.size()) << what;
        }
    }
}

// Binned, with densities, pressures and the accelerations of `terms` as a step computes them.
// `threads` bands of any size share the pair passes.
struct Evaluated {
    Particles particles;
    RowBands bands;
    std::vector<double> volume;
};
Evaluated evaluate_on_the_grid(const PointSet& set, std::uint64_t seed, const ModelParams& params, const Terms& terms,
                               double mass, std::size_t threads = 1) {
    Evaluated e{make_particles(set.points, seed), RowBands({.threads = threads, .minimum_share = 1}), {}};
    CellGrid grid(params.h);
    grid.bin(e.particles);
    compute_density(e.particles, grid, Kernels(params.h), mass, e.bands);
    compute_pressure(e.particles, params.k, params.rho0, mass, e.volume);
    Scene scene;
    scene.params = params;
    scene.terms = terms;
    const std::vector<double> no_pressure_terms;
    Accelerations(scene).compute(e.particles, e.bands, {e.volume, no_pressure_terms, mass});
    return e;
}

TEST(CellGrid, DensityAndAccelerationsMatchTheAllPairsOracleForEverySubsetOfTheTerms) {
    ModelParams params;
    // Every subset of the terms is its own instantiation of the pair loop.
    for (std::uint32_t bits = 0; bits <= all_of<Term>().bits(); ++bits) {
        Terms terms;
        for (const auto& [term, word] : Names<Term>::words) {
            if ((bits >> static_cast<unsigned>(term)) & 1u) terms.add(term);
        }
        SCOPED_TRACE("terms: " + words_of(terms));
        for (const auto& set : point_sets()) {
            params.h = set.h;
            const double mass = 0.07;
            const Particles particles = evaluate_on_the_grid(set, 13, params, terms, mass).particles;
            const auto truth = oracle::evaluate(particles, params, terms, mass);
            for (std::size_t i = 0; i < particles.size(); ++i) {
                EXPECT_NEAR(particles.rho[i], truth.rho[i], 1e-12 * truth.rho[i]) << set.name;
                EXPECT_NEAR(particles.p[i], truth.p[i], 1e-11 * params.k * truth.rho[i]) << set.name;
                const double scale = 1e-10 * (std::abs(truth.ax[i]) + std::abs(truth.ay[i]) + params.g);
                EXPECT_NEAR(particles.ax[i], truth.ax[i], scale) << set.name << " slot " << i;
                EXPECT_NEAR(particles.ay[i], truth.ay[i], scale) << set.name << " slot " << i;
                EXPECT_TRUE(std::isfinite(particles.ax[i]) && std::isfinite(particles.ay[i])) << set.name;
            }
        }
    }
}

// The pair list visits each pair once and gives both particles their terms; the sums must keep
// the bits of summing each particle's neighbours on its own, in slot order (pair_list.hpp), on any
// number of threads (row_bands.hpp). The truth here is that sum over every other particle in slot
// order, with the pair functions of kernels.hpp; particles outside the support add exact zeros,
// which leave the bits alone.
class PairPasses : public testing::TestWithParam<std::size_t> {};

TEST_P(PairPasses, GiveTheBitsOfEachParticlesOwnSumInSlotOrder) {
    const std::size_t threads = GetParam();
    ModelParams params;
    const Terms terms = all_of<Term>();
    for (const auto& set : point_sets()) {
        params.h = set.h;
        const Kernels kernels(params.h);
        const double mass = 0.07;
        const auto [particles, bands, volume] = evaluate_on_the_grid(set, 17, params, terms, mass, threads);
        // A band is whole rows, cut at shares of the particles: the random set's 100 rows give every
        // thread a band, the clustered set's 4 rows at least two.
        ASSERT_GE(bands.size(), std::min<std::size_t>(threads, 2)) << set.name;
        if (set.name == std::string("random")) {
            ASSERT_EQ(bands.size(), threads);
        }

        const std::size_t n = particles.size();
        const auto& x = particles.x;
        const auto& y = particles.y;
        const auto bits = [](double value) { return std::bit_cast<std::uint64_t>(value); };
        std::size_t mismatches = 0;
        for (std::size_t i = 0; i < n; ++i) {
            double density = 0.0;
            double pressure_x = 0.0, pressure_y = 0.0, viscous_x = 0.0, viscous_y = 0.0;
            for (std::size_t j = 0; j < n; ++j) {
                const double dx = x[i] - x[j], dy = y[i] - y[j];
                const double r2 = dx * dx + dy * dy;
                density += kernels.density_shape(r2);
                if (j == i) continue;
                const bool in_support = r2 < kernels.h2;
                const double q = std::sqrt(r2) * kernels.inverse_h;
                const double s_p = pressure_pair(in_support && r2 > 0.0, q, volume[j], particles.p[i], particles.p[j]);
                pressure_x += s_p * dx;
                pressure_y += s_p * dy;
                const double s_v = viscous_pair(in_support, q, volume[j]);
                viscous_x += s_v * (particles.vx[i] - particles.vx[j]);
                viscous_y += s_v * (particles.vy[i] - particles.vy[j]);
            }
            const double rho = mass * kernels.density_coefficient * density;
            double force_x = 0.0, force_y = 0.0;
            force_x += pressure_scale(kernels) * pressure_x;
            force_y += pressure_scale(kernels) * pressure_y;
            force_x += viscous_scale(kernels, params.mu) * viscous_x;
            force_y += viscous_scale(kernels, params.mu) * viscous_y;
            force_y += -rho * params.g;
            mismatches += bits(particles.rho[i]) != bits(rho);
            mismatches += bits(particles.ax[i]) != bits(force_x / rho);
            mismatches += bits(particles.ay[i]) != bits(force_y / rho);
        }
        EXPECT_EQ(mismatches, 0u) << set.name;
        // The list holds each interacting pair once: half of the oracle's neighbour count.
        std::size_t neighbours = 0;
        for (const auto& list : oracle::neighbours(particles, params.h)) neighbours += list.size();
        std::size_t listed = 0;
        for (std::size_t b = 0; b < bands.size(); ++b) listed += bands[b].pairs.first.back();
        EXPECT_EQ(2 * listed, neighbours) << set.name;
    }
}

INSTANTIATE_TEST_SUITE_P(OneToSevenThreads, PairPasses, testing::Values(1, 2, 3, 7),
                         [](const testing::TestParamInfo<std::size_t>& info) {
                             return std::to_string(info.param) + "_threads";
                         });

}  // namespace
}  // namespace sph
