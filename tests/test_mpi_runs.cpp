// Whole runs on the ranks this program was started on (CTest runs it on 1 to 4), against a
// one-rank run of the same scene inside each process: the same bits after every step, with
// threads on every rank, in both models, on walls of dummy particles, and after a restored state.
// Collective tests: EXPECT, never ASSERT, wherever a return would leave other ranks waiting.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "mpi_world.hpp"
#include "sph/parallel/mpi_comm.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

// Steps `tested` and `reference` side by side to the end: the energies after every step and the
// final states must be the same bits.
void expect_the_bits_of(Simulation& tested, Simulation& reference, const std::string& name) {
    while (!reference.finished()) {
        tested.step();
        reference.step();
        const Energies& a = tested.energies();
        const Energies& b = reference.energies();
        if (bits(a.kinetic) != bits(b.kinetic) || bits(a.potential) != bits(b.potential)) {
            ADD_FAILURE() << name << ": energies differ at step " << reference.steps_done();
            break;
        }
    }
    const Particles all = tested.gather();
    if (world->rank() == 0) {
        const Particles one = reference.gather();
        for (std::size_t id = 0; id < one.size(); ++id) {
            EXPECT_EQ(bits(all.x[id]), bits(one.x[id])) << name;
            EXPECT_EQ(bits(all.vy[id]), bits(one.vy[id])) << name;
        }
    }
}

TEST(Mpi, EnergiesAndStatesAreBitwiseThoseOfOneRank) {
    SerialComm serial;
    // Includes scenes with fewer particles than ranks: empty ranks take part in every collective.
    for (const std::string name : {"one-particle", "two-particles", "three-particles", "four-particles", "droplet"}) {
        Simulation parallel(scene(name, {"--T", "0.35"}), *world);
        Simulation reference(scene(name, {"--T", "0.35"}), serial);
        // The round drop on 4 ranks: 2 x 2 blocks, so that blocks of rows are checked too.
        if (name == "droplet" && world->size() == 4) {
            EXPECT_EQ(parallel.decomposition().blocks_per_strip(), 2);
        }
        expect_the_bits_of(parallel, reference, name);
    }
}

TEST(Mpi, TheConsistentModelKeepsTheBitsOfOneRankWithThreads) {
    // Its support is 2.6 spacings, so cells and halos are wider than the coursework's; the dam
    // break crosses the strips' cuts, with artificial and laminar viscosity, on both schemes.
    SerialComm serial;
    const Threading threads{.threads = 2, .minimum_share = 1};
    for (const std::string scheme : {"coursework", "second-order"}) {
        const Scene chosen = scene("dam-break", {"--model", "consistent", "--mu", "0.001", "--T", "0.1", "--scheme", scheme});
        Simulation parallel(chosen, *world, threads);
        Simulation reference(chosen, serial);
        expect_the_bits_of(parallel, reference, "dam-break, consistent, " + scheme);
    }
}

TEST(Mpi, WallsOfDummyParticlesKeepTheBitsOfOneRank) {
    // A wall particle's pressure comes from fluid up to a support away, beyond the halo of a rank
    // whose particles it pushes: the rank that owns its cell sends it. The dam break collapsing
    // on the floor, whose walls every cut crosses, both slips, both schemes, with threads.
    SerialComm serial;
    const Threading threads{.threads = 2, .minimum_share = 1};
    for (const auto& [slip, scheme] : {std::pair{"free-slip", "coursework"}, {"no-slip", "second-order"}}) {
        const Scene chosen = scene("dam-break", {"--model", "consistent", "--walls", "dummy-particles", "--wall-slip",
                                                 slip, "--mu", "0.001", "--T", "0.1", "--scheme", scheme});
        Simulation parallel(chosen, *world, threads);
        Simulation reference(chosen, serial);
        expect_the_bits_of(parallel, reference, std::string("dam-break, dummy walls, ") + slip + ", " + scheme);
    }
}

TEST(Mpi, ThreadsOnEveryRankKeepTheBitsOfOneThreadOnOneRank) {
    // Shares of a single particle, so that these small scenes make bands of one or two rows and
    // every stage's shares meet at many boundaries; both schemes.
    SerialComm serial;
    const Threading threads{.threads = 3, .minimum_share = 1};
    for (const auto& [name, scheme] : {std::pair{"dam-break", "coursework"}, {"droplet", "coursework"},
                                       {"block-drop", "second-order"}}) {
        const Scene chosen = scene(name, {"--T", "0.04", "--scheme", scheme});
        Simulation threaded(chosen, *world, threads);
        Simulation reference(chosen, serial);
        expect_the_bits_of(threaded, reference, name);
    }
}

TEST(Mpi, ARestoredStateContinuesAsOnOneRank) {
    // The kept state holds only owned particles: put back on several ranks, the run continues to
    // the bits of an uninterrupted one-rank run (second-order scheme: accelerations kept too).
    SerialComm serial;
    const Scene dam = scene("dam-break", {"--T", "0.1", "--scheme", "second-order"});
    Simulation parallel(dam, *world), reference(dam, serial);
    for (int s = 0; s < 300; ++s) parallel.step();
    const Snapshot kept = parallel.last_good_state();
    for (int s = 0; s < 100; ++s) parallel.step();
    parallel.restore(kept);
    while (!parallel.finished()) parallel.step();
    while (!reference.finished()) reference.step();
    EXPECT_EQ(bits(parallel.energies().total), bits(reference.energies().total));
    const Particles all = parallel.gather();
    if (world->rank() == 0) {
        const Particles one = reference.gather();
        for (std::size_t id = 0; id < one.size(); ++id) EXPECT_EQ(bits(all.y[id]), bits(one.y[id])) << id;
    }
}

}  // namespace
}  // namespace sph
