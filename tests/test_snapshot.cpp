// The kept state is whole: a run put back to it continues exactly as it did the first time, in
// both schemes and both step modes, on one thread or several; a step stopped early goes back to it.
#include <gtest/gtest.h>

#include <bit>

#include "scheme_cases.hpp"
#include "sph/io/run_config.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

using Case = testing::SchemeCase;

class SnapshotRestore : public ::testing::TestWithParam<Case> {};

// Runs `scene` for 60 steps, keeps the state after 59, runs to the end, goes back to the kept
// state and runs to the end again: the same bits, on one thread and on three with shares of one
// particle (on one rank the kept state is the binning's, reordered by shares too).
void expect_restore_continues_to_the_same_bits(const Scene& scene) {
    SerialComm comm;
    const auto bits = [](double value) { return std::bit_cast<std::uint64_t>(value); };
    Particles one_thread;
    for (const Threading& threading : {Threading{}, Threading{.threads = 3, .minimum_share = 1}}) {
        Simulation run(scene, comm, threading);
        for (int s = 0; s < 60; ++s) run.step();
        const Snapshot kept = run.last_good_state();  // the state after 59 steps
        ASSERT_EQ(kept.stepping.clock.steps, 59);
        while (!run.finished()) run.step();
        const Particles first = run.gather();
        const Energies energies = run.energies();
        const long steps = run.steps_done();

        run.restore(kept);
        EXPECT_EQ(run.steps_done(), 59);
        while (!run.finished()) run.step();
        EXPECT_EQ(run.steps_done(), steps);
        const Particles second = run.gather();
        if (one_thread.size() == 0) one_thread = first;
        for (std::size_t id = 0; id < first.size(); ++id) {
            ASSERT_EQ(bits(first.x[id]), bits(second.x[id])) << id;
            ASSERT_EQ(bits(first.vy[id]), bits(second.vy[id])) << id;
            ASSERT_EQ(bits(first.rho[id]), bits(second.rho[id])) << id;
            ASSERT_EQ(bits(first.x[id]), bits(one_thread.x[id])) << id << " on " << threading.threads << " threads";
        }
        EXPECT_EQ(bits(energies.total), bits(run.energies().total));
        EXPECT_EQ(run.step_record().steps(), steps);
    }
}

TEST_P(SnapshotRestore, ContinuesToTheSameBits) {
    // dt = 5e-4 binds the acoustic limit in adaptive mode: unequal steps and landings.
    expect_restore_continues_to_the_same_bits(
        load_run_config({"--case", "dam-break", "--T", "0.1", "--dt", "5e-4", "--scheme", GetParam().scheme,
                         "--dt-mode", GetParam().mode})
            .scene);
}

TEST(SnapshotRestore, TheConsistentModelContinuesToTheSameBits) {
    // Its density is carried (continuity, with diffusion): the kept state holds the density's own
    // part, and walls of dummy particles.
    expect_restore_continues_to_the_same_bits(
        load_run_config({"--case", "dam-break", "--model", "consistent", "--walls", "dummy-particles", "--T", "0.02"})
            .scene);
}

TEST(SnapshotRestore, AStepThatCollapsesGoesBackToTheStateItStartedFrom) {
    // k = 1e12: the first adaptive step falls below a millionth of dt = 1 s, so the step stops
    // after the state was kept and before its kick and drift.
    const Scene scene =
        load_run_config({"--case", "dam-break", "--dt-mode", "adaptive", "--dt", "1", "--k", "1e12", "--T", "1"}).scene;
    SerialComm comm;
    Simulation run(scene, comm);
    const Particles start = run.gather();
    EXPECT_THROW(run.step(), Unstable);
    const Particles back = run.gather();
    ASSERT_EQ(back.size(), start.size());
    const auto bits = [](double value) { return std::bit_cast<std::uint64_t>(value); };
    for (std::size_t id = 0; id < start.size(); ++id) {
        ASSERT_EQ(bits(back.x[id]), bits(start.x[id])) << id;
        ASSERT_EQ(bits(back.y[id]), bits(start.y[id])) << id;
        ASSERT_EQ(bits(back.vx[id]), bits(start.vx[id])) << id;
        ASSERT_EQ(bits(back.vy[id]), bits(start.vy[id])) << id;
    }
}

INSTANTIATE_TEST_SUITE_P(Schemes, SnapshotRestore, testing::every_scheme_and_mode(), testing::scheme_case_name);

}  // namespace
}  // namespace sph
