// The decomposition on the ranks this program was started on (CTest runs it on 1 to 4), checked
// against a one-rank run of the same scene inside each process and against brute force.
// Collective tests: EXPECT, never ASSERT, wherever a return would leave other ranks waiting.
#include <gtest/gtest.h>

#include <bit>
#include <map>
#include <memory>
#include <set>

#include "sph/io/run_config.hpp"
#include "sph/model/initial_conditions.hpp"
#include "sph/parallel/mpi_comm.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

Comm* world = nullptr;

Scene scene(const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--case", name};
    args.insert(args.end(), extra.begin(), extra.end());
    return load_run_config(args).scene;
}

std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

// This rank's particles by id, with whether it owns them.
struct Local {
    double x, y, rho, p;
    bool owned;
};
std::map<std::int64_t, Local> by_id(const Simulation& simulation) {
    std::map<std::int64_t, Local> local;
    const Particles& p = simulation.particles();
    for (std::size_t k = 0; k < p.size(); ++k) local[p.id[k]] = {p.x[k], p.y[k], p.rho[k], p.p[k], simulation.owned(k)};
    return local;
}

// A scene whose particles are `state`'s, as explicit points in id order.
Scene snapshot(const Scene& original, const Particles& state) {
    Scene scene = original;
    scene.particles = {};
    for (std::size_t id = 0; id < state.size(); ++id) scene.particles.points.push_back({state.x[id], state.y[id]});
    return scene;
}

TEST(Mpi, HaloHoldsEveryNeighbourWithTheOwnersDensity) {
    // Halo copies are fresh right after the exchange, which a Simulation's construction ends
    // with: build one from snapshots of a one-rank run at several moments of it.
    SerialComm serial;
    for (const std::string name : {"dam-break", "droplet", "block-drop"}) {
        Simulation run(scene(name), serial);
        for (int round = 0; round < 3; ++round) {
            const Scene moment = snapshot(run.scene(), run.gather());
            Simulation parallel(moment, *world);
            Simulation reference(moment, serial);
            const auto local = by_id(parallel);
            const auto truth = by_id(reference);
            const double h = parallel.params().h;
            std::size_t halo = 0;
            for (const auto& [id, mine] : local) {
                // Halo copies carry their owner's position and density, to the bit.
                const Local& want = truth.at(id);
                EXPECT_EQ(bits(mine.x), bits(want.x)) << name << " id " << id;
                EXPECT_EQ(bits(mine.rho), bits(want.rho)) << name << " id " << id;
                EXPECT_EQ(bits(mine.p), bits(want.p)) << name << " id " << id;
                if (!mine.owned) {
                    ++halo;
                    continue;
                }
                // Brute force: every particle closer than h to an owned one is here.
                for (const auto& [other, state] : truth) {
                    const double dx = state.x - mine.x, dy = state.y - mine.y;
                    if (dx * dx + dy * dy < h * h) {
                        EXPECT_TRUE(local.count(other)) << name << ": neighbour " << other << " of " << id << " missing";
                    }
                }
            }
            // Nothing beyond one column past the strip: the halo is whole cells, no more.
            const auto& cuts = parallel.decomposition().cuts();
            const CellGrid grid(h);
            for (const auto& [id, mine] : local) {
                const int column = grid.column_of(mine.x);
                EXPECT_GE(column, cuts[world->rank()] - 1) << name;
                EXPECT_LE(column, cuts[world->rank() + 1]) << name;
            }
            if (world->size() > 1 && parallel.owned_count() > 0) {
                EXPECT_GT(halo, 0u) << name;
            }
            for (int s = 0; s < 1500; ++s) run.step();
        }
    }
}

TEST(Mpi, MigrationKeepsEveryParticleExactlyOnce) {
    Simulation simulation(scene("dam-break"), *world);
    const auto cuts_before = simulation.decomposition().cuts();
    for (int s = 0; s < 2000; ++s) simulation.step();
    std::vector<std::int64_t> owned = {static_cast<std::int64_t>(simulation.owned_count())};
    world->sum_all(owned);
    EXPECT_EQ(owned[0], 400);
    const Particles all = simulation.gather();
    if (world->rank() == 0) {
        std::set<std::int64_t> ids(all.id.begin(), all.id.end());
        EXPECT_EQ(ids.size(), 400u);
        EXPECT_EQ(*ids.begin(), 0);
        EXPECT_EQ(*ids.rbegin(), 399);
    }
    if (world->size() > 1) {
        EXPECT_NE(simulation.decomposition().cuts(), cuts_before) << "nothing migrated";
    }
}

TEST(Mpi, EnergiesAndStatesAreBitwiseThoseOfOneRank) {
    SerialComm serial;
    // Includes scenes with fewer particles than ranks: empty ranks take part in every collective.
    for (const std::string name : {"one-particle", "two-particles", "three-particles", "four-particles", "droplet"}) {
        Simulation parallel(scene(name, {"--T", "0.35"}), *world);
        Simulation reference(scene(name, {"--T", "0.35"}), serial);
        while (!reference.finished()) {
            parallel.step();
            reference.step();
            const Energies& a = parallel.energies();
            const Energies& b = reference.energies();
            if (bits(a.kinetic) != bits(b.kinetic) || bits(a.potential) != bits(b.potential)) {
                ADD_FAILURE() << name << ": energies differ at step " << reference.steps_done();
                break;
            }
        }
        const Particles all = parallel.gather();
        if (world->rank() == 0) {
            const Particles one = reference.gather();
            for (std::size_t id = 0; id < one.size(); ++id) {
                EXPECT_EQ(bits(all.x[id]), bits(one.x[id])) << name;
                EXPECT_EQ(bits(all.vy[id]), bits(one.vy[id])) << name;
            }
        }
    }
}

TEST(Mpi, RebalanceMovesTheCutsAsTheColumnCollapses) {
    // The dam break starts in the left fifth of the box and runs to the far wall: cuts by count
    // must follow it, keeping the busiest rank within 10 % of the mean (to a column's worth).
    Simulation simulation(scene("dam-break", {"--T", "0.6"}), *world);
    const auto start = simulation.decomposition().cuts();
    while (!simulation.finished()) simulation.step();
    const auto end = simulation.decomposition().cuts();
    if (world->size() > 1) {
        EXPECT_GT(simulation.load_balance().rebalances, 0);
        EXPECT_GT(end[1], start[1]) << "the first cut should move right with the fluid";
        EXPECT_LT(simulation.load_balance().mean_imbalance, 1.15);
    }
    std::vector<std::int64_t> most = {static_cast<std::int64_t>(simulation.owned_count())};
    const double busiest = world->max_all(static_cast<double>(most[0]));
    const double mean = 400.0 / world->size();
    // One column of the spread-out fluid holds a few particles: allow that much above 10 %.
    EXPECT_LE(busiest, 1.1 * mean + 12) << "busiest rank owns " << busiest;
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
