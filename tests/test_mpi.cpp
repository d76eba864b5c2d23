// The decomposition on the ranks this program was started on (CTest runs it on 1 to 4): halo
// exchanges, migration and the balanced cuts, checked against brute force. Whole runs against one
// rank are in test_mpi_runs.cpp, in the same program.
// Collective tests: EXPECT, never ASSERT, wherever a return would leave other ranks waiting.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "sph/io/run_config.hpp"
#include "sph/model/density.hpp"
#include "sph/parallel/halo_exchange.hpp"
#include "sph/parallel/load_balancer.hpp"
#include "sph/parallel/mpi_comm.hpp"
#include "sph/run/simulation.hpp"
#include "mpi_world.hpp"

namespace sph {

Comm* world = nullptr;

namespace {

// The same random particles on every rank, every field distinct, clustered so that strips differ
// in width: the global truth the exchange is checked against.
Particles random_particles(std::size_t n) {
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Particles all;
    all.resize(n);
    for (std::size_t id = 0; id < n; ++id) {
        all.x[id] = std::pow(unit(random), 2.0);
        all.y[id] = unit(random);
        all.vx[id] = unit(random) - 0.5;
        all.vy[id] = unit(random) - 0.5;
        all.ax[id] = 100 * unit(random);
        all.ay[id] = -100 * unit(random);
        all.id[id] = static_cast<std::int64_t>(id);
    }
    return all;
}

// This rank's share of `all` by ids, round robin, as a run starts.
Particles share_of(const Particles& all) {
    const int rank = world->rank(), ranks = world->size();
    Particles mine;
    for (std::size_t id = rank; id < all.size(); id += ranks) {
        for (auto [from, to] : {std::pair{&all.x, &mine.x}, {&all.y, &mine.y}, {&all.vx, &mine.vx},
                                {&all.vy, &mine.vy}, {&all.ax, &mine.ax}, {&all.ay, &mine.ay}}) {
            to->push_back((*from)[id]);
        }
        mine.id.push_back(static_cast<std::int64_t>(id));
    }
    mine.rho.assign(mine.size(), 0.0);
    mine.p.assign(mine.size(), 0.0);
    return mine;
}

// As a run starts: the first cuts from `mine`, owned as given, then the exchange (with every rank,
// after own_all), binning and the plan.
void first_exchange(Particles& mine, HaloExchange& halo, LoadBalancer& balancer, CellGrid& grid) {
    halo.own_all(mine.size());
    balancer.place(mine, halo.owned_slots(), grid);
    halo.exchange_particles(mine, balancer.blocks(), grid, /*reach_every_rank=*/false);
    grid.bin(mine, halo.kept_slots());
    halo.plan(mine.size(), grid, balancer.blocks());
}

// After an exchange, binning and plan: this rank owns exactly the particles of its block and
// holds every particle of the cells around it, each with the values of `all` to the bit; over
// the ranks, each particle is owned once.
void expect_block_and_whole_halo(const Particles& mine, const Particles& all, const HaloExchange& halo,
                                 const BlockDecomposition& blocks, const CellGrid& grid, bool with_accelerations) {
    const std::size_t n = all.size();
    const int rank = world->rank(), ranks = world->size();
    // Each copy carries its particle's values, to the bit, and sits where the cuts say.
    const CellBlock& own = blocks.block(rank);
    const auto near_block = [&](int column, int row) {  // within one cell of this rank's block
        return !own.empty() && column >= own.column_begin - 1 && column <= own.column_end &&
               row >= own.row_begin - 1 && row <= own.row_end;
    };
    std::vector<std::int64_t> owners(n, 0);
    std::size_t copies = 0;
    std::vector<bool> present(n, false);
    for (std::size_t k = 0; k < mine.size(); ++k) {
        const auto id = static_cast<std::size_t>(mine.id[k]);
        present[id] = true;
        EXPECT_EQ(bits(mine.x[k]), bits(all.x[id]));
        EXPECT_EQ(bits(mine.y[k]), bits(all.y[id]));
        EXPECT_EQ(bits(mine.vx[k]), bits(all.vx[id]));
        EXPECT_EQ(bits(mine.vy[k]), bits(all.vy[id]));
        if (with_accelerations) {
            EXPECT_EQ(bits(mine.ax[k]), bits(all.ax[id]));
            EXPECT_EQ(bits(mine.ay[k]), bits(all.ay[id]));
        }
        const int column = grid.column_of(mine.x[k]), row = grid.row_of(mine.y[k]);
        const bool inside = own.contains(column, row);
        EXPECT_EQ(halo.owned(k), inside) << "id " << id << " in cell " << column << ", " << row;
        if (inside) ++owners[id];
        if (!inside) {
            ++copies;
            EXPECT_TRUE(near_block(column, row)) << "a copy beyond the halo cells";
        }
    }
    // Brute force: every particle of the block and of the cells around it is here.
    for (std::size_t id = 0; id < n; ++id) {
        if (near_block(grid.column_of(all.x[id]), grid.row_of(all.y[id]))) {
            EXPECT_TRUE(present[id]) << "id " << id << " missing";
        }
    }
    world->sum_all(owners);
    for (std::size_t id = 0; id < n; ++id) EXPECT_EQ(owners[id], 1) << "id " << id << " owned by several ranks or none";
    if (ranks > 1 && !own.empty()) {
        EXPECT_GT(copies, 0u);
    }
}

TEST(Mpi, HaloExchangeGivesEveryRankItsBlockAndWholeHaloCellsWithTheOwnersValues) {
    const std::size_t n = 3000;
    const Particles all = random_particles(n);
    const double h = 0.02;
    CellGrid grid(h);
    Particles mine = share_of(all);
    HaloExchange halo(*world, /*carry_accelerations=*/true);
    LoadBalancer balancer(*world, grid.domain_columns(), grid.domain_rows());
    first_exchange(mine, halo, balancer, grid);
    const BlockDecomposition& blocks = balancer.blocks();
    expect_block_and_whole_halo(mine, all, halo, blocks, grid, /*with_accelerations=*/true);

    // A field crosses with no ids: each halo slot gets its owner's value.
    std::vector<double> field(mine.size());
    for (std::size_t k = 0; k < mine.size(); ++k) field[k] = halo.owned(k) ? 1.0 + mine.y[k] : -1.0;
    halo.exchange_field(field);
    for (std::size_t k = 0; k < mine.size(); ++k) EXPECT_EQ(bits(field[k]), bits(1.0 + mine.y[k]));

    // And rank 0 gathers each particle once.
    const Particles gathered = halo.gather(mine, n, n);
    if (world->rank() == 0) {
        ASSERT_EQ(gathered.size(), n);
        for (std::size_t id = 0; id < n; ++id) EXPECT_EQ(bits(gathered.vy[id]), bits(all.vy[id]));
    }
}

TEST(Mpi, ParticlesThatMoveLessThanACellReachTheirNewOwnersThroughTheNeighboursAlone) {
    // Every particle moves by up to 0.9 h each way (cells are a hair wider than h): none leaves
    // the reach of its block, so the exchange after goes to the neighbours only, and migration
    // and halos must come out as brute force says.
    const std::size_t n = 3000;
    Particles all = random_particles(n);
    const double h = 0.02;
    CellGrid grid(h);
    Particles mine = share_of(all);
    HaloExchange halo(*world, /*carry_accelerations=*/false);
    LoadBalancer balancer(*world, grid.domain_columns(), grid.domain_rows());
    first_exchange(mine, halo, balancer, grid);
    const BlockDecomposition& blocks = balancer.blocks();
    const auto step = [&](std::size_t id) {  // the same on every rank
        std::mt19937_64 random(id);
        std::uniform_real_distribution<double> within(-0.9 * h, 0.9 * h);
        const double dx = within(random);
        return std::pair{dx, within(random)};
    };
    long crossings = 0;  // particles whose cell's owner changes
    for (std::size_t id = 0; id < n; ++id) {
        const int before = blocks.owner(grid.column_of(all.x[id]), grid.row_of(all.y[id]));
        all.x[id] += step(id).first;
        all.y[id] += step(id).second;
        if (blocks.owner(grid.column_of(all.x[id]), grid.row_of(all.y[id])) != before) ++crossings;
    }
    if (world->size() > 1) {
        EXPECT_GT(crossings, 10);
    }
    ParticleExtent extent;
    for (std::size_t k = 0; k < mine.size(); ++k) {
        if (!halo.owned(k)) continue;
        const auto [dx, dy] = step(static_cast<std::size_t>(mine.id[k]));
        mine.x[k] += dx;
        mine.y[k] += dy;
        extent.include(mine.x[k], mine.y[k]);
    }
    EXPECT_FALSE(world->any(halo.leaves_neighbourhood(extent, grid)));
    const long every_rank = halo.traffic().all_rank_exchanges;
    halo.exchange_particles(mine, blocks, grid, false);
    EXPECT_EQ(halo.traffic().all_rank_exchanges, every_rank);
    grid.bin(mine, halo.kept_slots());
    halo.plan(mine.size(), grid, blocks);
    expect_block_and_whole_halo(mine, all, halo, blocks, grid, /*with_accelerations=*/false);
}

TEST(Mpi, ExchangesGoToTheBlocksAroundUnlessAParticleJumpsFurther) {
    const std::size_t n = 3000;
    Particles mine = random_particles(n);
    const int rank = world->rank(), ranks = world->size();
    // Every particle starts on rank 0, so the first exchange reaches every block.
    if (rank != 0) mine.resize(0);
    CellGrid grid(0.02);
    HaloExchange halo(*world, /*carry_accelerations=*/false);
    halo.own_all(mine.size());
    LoadBalancer balancer(*world, grid.domain_columns(), grid.domain_rows());
    balancer.place(mine, halo.owned_slots(), grid);
    const BlockDecomposition& blocks = balancer.blocks();
    // As a step does: the flag comes from every rank's owned extent, or-ed over the ranks.
    const auto exchange = [&] {
        ParticleExtent extent;
        for (std::size_t k = 0; k < mine.size(); ++k) {
            if (halo.owned(k)) extent.include(mine.x[k], mine.y[k]);
        }
        const bool leaves = world->any(halo.leaves_neighbourhood(extent, grid));
        halo.exchange_particles(mine, blocks, grid, leaves);
        grid.bin(mine, halo.kept_slots());
        halo.plan(mine.size(), grid, blocks);
        return leaves;
    };
    exchange();  // the share-out from rank 0
    const long first = halo.traffic().all_rank_exchanges;
    EXPECT_EQ(first, ranks > 1 ? 1 : 0) << "the owners own_all() made reach every rank";
    // Nothing moved: the next exchange is the neighbours' alone.
    const std::int64_t messages = halo.traffic().messages;
    EXPECT_FALSE(exchange());
    EXPECT_EQ(halo.traffic().all_rank_exchanges, first);
    EXPECT_EQ(halo.traffic().messages - messages, static_cast<std::int64_t>(blocks.neighbours(rank).size()));
    // A particle of rank 0's block (the bottom left one) jumps to the top right cell. That
    // exchange must reach beyond the neighbours when its new owner, or a rank that needs that
    // cell as halo, is not among rank 0's neighbours: on 3 strips or 4, not on 2 x 2 blocks.
    const double corner = 0.999;
    const int column = grid.column_of(corner), row = grid.row_of(corner);
    const int to = blocks.owner(column, row);
    std::int64_t jumped[] = {0, 0, 0};  // how many, its id, whether that is far
    if (rank == 0) {
        const auto k = static_cast<std::size_t>(std::find(halo.owned_slots().begin(), halo.owned_slots().end(), 1) -
                                                halo.owned_slots().begin());
        mine.x[k] = corner;
        mine.y[k] = corner;
        jumped[0] = 1;
        jumped[1] = mine.id[k];
        const RankSet halo_ranks = blocks.halo_ranks(column, row);
        std::vector<int> destinations(halo_ranks.begin(), halo_ranks.end());
        destinations.push_back(to);
        const auto& around = blocks.neighbours(rank);
        for (const int d : destinations) {
            if (d != rank && std::find(around.begin(), around.end(), d) == around.end()) jumped[2] = 1;
        }
    }
    world->sum_all(jumped);
    EXPECT_EQ(jumped[0], 1);
    const bool far = jumped[2] != 0;
    EXPECT_EQ(far, ranks > 2 && blocks.blocks_per_strip() == 1) << blocks.strips() << " strips";
    EXPECT_EQ(exchange(), ranks > 1) << "the jump leaves the reach of rank 0's block";
    EXPECT_EQ(halo.traffic().all_rank_exchanges, 2 * first);
    for (std::size_t k = 0; k < mine.size(); ++k) {
        if (mine.id[k] == jumped[1] && halo.owned(k)) {
            EXPECT_EQ(rank, to);
            EXPECT_EQ(mine.x[k], corner);
        }
    }
    std::vector<std::int64_t> owners(n, 0);
    for (std::size_t k = 0; k < mine.size(); ++k) {
        if (halo.owned(k)) ++owners[static_cast<std::size_t>(mine.id[k])];
    }
    world->sum_all(owners);
    for (std::size_t id = 0; id < n; ++id) EXPECT_EQ(owners[id], 1) << "id " << id;
}

TEST(Mpi, BalancedCutsLeaveTheBusiestRankWithinAColumnAndARowOfTheMean) {
    // Cuts at count quantiles: each of P_x strips is off N / P_x by at most the largest column,
    // each of its P_y blocks off the strip's share by at most its largest row, so a block holds at
    // most N / P + largest column / P_y + largest row. Checked on states of the dam break as it
    // spreads, rebuilt from their positions.
    SerialComm serial;
    Simulation run(scene("dam-break"), serial);
    for (int round = 0; round < 4; ++round) {
        const Particles state = run.gather();
        Scene moment = run.scene();
        moment.particles = {};
        for (std::size_t id = 0; id < state.size(); ++id) moment.particles.points.push_back({state.x[id], state.y[id]});
        Simulation parallel(moment, *world);
        const CellGrid grid(moment.params.h);
        std::vector<long> per_column(grid.domain_columns(), 0), per_row(grid.domain_rows(), 0);
        for (std::size_t id = 0; id < state.size(); ++id) {
            ++per_column[grid.column_of(state.x[id])];
            ++per_row[grid.row_of(state.y[id])];
        }
        const long largest_column = *std::max_element(per_column.begin(), per_column.end());
        const long largest_row = *std::max_element(per_row.begin(), per_row.end());
        const int per_strip = parallel.decomposition().blocks_per_strip();
        const double bound = std::ceil(400.0 / world->size()) + static_cast<double>(largest_column) / per_strip +
                             (per_strip > 1 ? static_cast<double>(largest_row) : 0.0);
        const double busiest = world->max_all(static_cast<double>(parallel.owned_count()));
        EXPECT_LE(busiest, bound) << "round " << round << ", " << parallel.decomposition().strips() << " strips";
        for (int s = 0; s < 1500; ++s) run.step();
    }
}

TEST(Mpi, MigrationMovesParticlesBetweenRanksAndKeepsEachOnceOwned) {
    Simulation simulation(scene("dam-break"), *world);
    const auto owner_by_id = [&] {
        std::vector<std::int64_t> owner(simulation.global_count(), 0);
        for (std::size_t k = 0; k < simulation.particles().size(); ++k) {
            if (simulation.owned(k)) owner[static_cast<std::size_t>(simulation.particles().id[k])] += world->rank() + 1;
        }
        world->sum_all(owner);
        return owner;
    };
    const auto before = owner_by_id();
    for (int s = 0; s < 2000; ++s) simulation.step();
    const auto after = owner_by_id();
    std::size_t moved = 0;
    std::vector<std::int64_t> count(after.size(), 0);
    for (std::size_t k = 0; k < simulation.particles().size(); ++k) {
        if (simulation.owned(k)) ++count[static_cast<std::size_t>(simulation.particles().id[k])];
    }
    world->sum_all(count);
    for (std::size_t id = 0; id < after.size(); ++id) {
        EXPECT_EQ(count[id], 1) << "id " << id;
        if (after[id] != before[id]) ++moved;
    }
    // The fluid runs across the strips: on several ranks, particles change owner.
    if (world->size() > 1) {
        EXPECT_GT(moved, 10u);
    } else {
        EXPECT_EQ(moved, 0u);
    }
}

TEST(Mpi, RebalanceMovesTheCutsAsTheColumnCollapses) {
    // The dam break starts in the left fifth of the box and runs to the far wall: cuts by count
    // must follow it.
    Simulation simulation(scene("dam-break", {"--T", "0.6"}), *world);
    const auto start = simulation.decomposition().column_cuts();
    while (!simulation.finished()) simulation.step();
    const auto end = simulation.decomposition().column_cuts();
    if (world->size() > 1) {
        EXPECT_GT(simulation.load_balance().rebalances, 0);
        EXPECT_GT(end[1], start[1]) << "the first cut should move right with the fluid";
        EXPECT_LT(simulation.load_balance().mean_imbalance, 1.15);
    }
}

}  // namespace
}  // namespace sph

int main(int argc, char** argv) {
    auto comm = sph::make_world_comm(argc, argv);
    sph::world = comm.get();
    ::testing::InitGoogleTest(&argc, argv);
    const int failed = RUN_ALL_TESTS();
    return comm->any(failed != 0) ? 1 : 0;
}
