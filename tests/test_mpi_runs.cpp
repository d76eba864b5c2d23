// Whole runs on the ranks this program was started on (CTest runs it on 1 to 4), against a
// one-rank run of the same scene inside rank 0's process: the same bits after every step, with
// threads on every rank, in both models, on walls of dummy particles, and after a restored state.
// Collective tests: EXPECT, never ASSERT, wherever a return would leave other ranks waiting.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <utility>

#include "mpi_world.hpp"
#include "sph/parallel/mpi_comm.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

// Steps `tested` to the end beside a one-rank run of `chosen` on rank 0 alone (a copy on every
// rank would multiply the test's work by the ranks, on a machine that has fewer cores): the
// energies after every step and the final states must be the same bits. Every rank steps to the
// end even past a difference, since a step is collective.
void expect_the_bits_of(Simulation& tested, const Scene& chosen, const std::string& name) {
    SerialComm serial;
    std::optional<Simulation> reference;
    if (world->rank() == 0) reference.emplace(chosen, serial);
    bool differed = false;
    while (!tested.finished()) {
        tested.step();
        if (!reference || differed) continue;
        reference->step();
        const Energies& a = tested.energies();
        const Energies& b = reference->energies();
        if (bits(a.kinetic) != bits(b.kinetic) || bits(a.potential) != bits(b.potential)) {
            ADD_FAILURE() << name << ": energies differ at step " << reference->steps_done();
            differed = true;
        }
    }
    const Particles all = tested.gather();
    if (reference && !differed) {
        EXPECT_TRUE(reference->finished()) << name << ": the one-rank run has steps left";
        const Particles one = reference->gather();
        for (std::size_t id = 0; id < one.size(); ++id) {
            EXPECT_EQ(bits(all.x[id]), bits(one.x[id])) << name;
            EXPECT_EQ(bits(all.vy[id]), bits(one.vy[id])) << name;
        }
    }
}

TEST(Mpi, EnergiesAndStatesAreBitwiseThoseOfOneRank) {
    // Includes scenes with fewer particles than ranks: empty ranks take part in every collective.
    for (const std::string name : {"one-particle", "two-particles", "three-particles", "four-particles", "droplet"}) {
        const Scene chosen = scene(name, {"--T", "0.35"});
        Simulation parallel(chosen, *world);
        // The round drop on 4 ranks: 2 x 2 blocks, so that blocks of rows are checked too.
        if (name == "droplet" && world->size() == 4) {
            EXPECT_EQ(parallel.decomposition().blocks_per_strip(), 2);
        }
        expect_the_bits_of(parallel, chosen, name);
    }
}

TEST(Mpi, TheConsistentModelKeepsTheBitsOfOneRankWithThreads) {
    // Its support is 2.6 spacings, so cells and halos are wider than the coursework's; the dam
    // break crosses the strips' cuts, with artificial and laminar viscosity, on both schemes.
    const Threading threads{.threads = 2, .minimum_share = 1};
    for (const std::string scheme : {"coursework", "second-order"}) {
        const Scene chosen = scene("dam-break", {"--model", "consistent", "--mu", "0.001", "--T", "0.1", "--scheme", scheme});
        Simulation parallel(chosen, *world, threads);
        expect_the_bits_of(parallel, chosen, "dam-break, consistent, " + scheme);
    }
}

TEST(Mpi, WallsOfDummyParticlesKeepTheBitsOfOneRank) {
    // A wall particle's pressure comes from fluid up to a support away, beyond the halo of a rank
    // whose particles it pushes: the rank that owns its cell sends it. The dam break collapsing
    // on the floor, whose walls every cut crosses, both slips, both schemes, with threads.
    const Threading threads{.threads = 2, .minimum_share = 1};
    for (const auto& [slip, scheme] : {std::pair{"free-slip", "coursework"}, {"no-slip", "second-order"}}) {
        const Scene chosen = scene("dam-break", {"--model", "consistent", "--walls", "dummy-particles", "--wall-slip",
                                                 slip, "--mu", "0.001", "--T", "0.1", "--scheme", scheme});
        Simulation parallel(chosen, *world, threads);
        expect_the_bits_of(parallel, chosen, std::string("dam-break, dummy walls, ") + slip + ", " + scheme);
    }
}

TEST(Mpi, ThreadsOnEveryRankKeepTheBitsOfOneThreadOnOneRank) {
    // Shares of a single particle, so that these small scenes make bands of one or two rows and
    // every stage's shares meet at many boundaries; both schemes.
    const Threading threads{.threads = 3, .minimum_share = 1};
    for (const auto& [name, scheme] : {std::pair{"dam-break", "coursework"}, {"droplet", "coursework"},
                                       {"block-drop", "second-order"}}) {
        const Scene chosen = scene(name, {"--T", "0.04", "--scheme", scheme});
        Simulation threaded(chosen, *world, threads);
        expect_the_bits_of(threaded, chosen, name);
    }
}

TEST(Mpi, ARestoredStateContinuesAsOnOneRank) {
    // The kept state holds only owned particles: put back on several ranks, the run continues to
    // the bits of an uninterrupted one-rank run (second-order scheme: accelerations kept too).
    const Scene dam = scene("dam-break", {"--T", "0.1", "--scheme", "second-order"});
    Simulation parallel(dam, *world);
    for (int s = 0; s < 300; ++s) parallel.step();
    const Snapshot kept = parallel.last_good_state();
    for (int s = 0; s < 100; ++s) parallel.step();
    parallel.restore(kept);
    while (!parallel.finished()) parallel.step();
    const Particles all = parallel.gather();
    if (world->rank() == 0) {
        SerialComm serial;
        Simulation reference(dam, serial);
        while (!reference.finished()) reference.step();
        EXPECT_EQ(bits(parallel.energies().total), bits(reference.energies().total));
        const Particles one = reference.gather();
        for (std::size_t id = 0; id < one.size(); ++id) EXPECT_EQ(bits(all.y[id]), bits(one.y[id])) << id;
    }
}

}  // namespace
}  // namespace sph
