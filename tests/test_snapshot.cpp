// The kept state is whole: a run put back to it continues exactly as it did the first time, in
// both schemes and both step modes.
#include <gtest/gtest.h>

#include <bit>

#include "sph/io/run_config.hpp"
#include "scheme_cases.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

using Case = testing::SchemeCase;

class SnapshotRestore : public ::testing::TestWithParam<Case> {};

TEST_P(SnapshotRestore, ContinuesToTheSameBits) {
    // dt = 5e-4 binds the acoustic limit in adaptive mode: unequal steps and landings.
    const Scene scene = load_run_config({"--case", "dam-break", "--T", "0.1", "--dt", "5e-4", "--scheme",
                                         GetParam().scheme, "--dt-mode", GetParam().mode})
                            .scene;
    SerialComm comm;
    Simulation run(scene, comm);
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
    for (std::size_t id = 0; id < first.size(); ++id) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(first.x[id]), std::bit_cast<std::uint64_t>(second.x[id])) << id;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(first.vy[id]), std::bit_cast<std::uint64_t>(second.vy[id])) << id;
    }
    EXPECT_EQ(std::bit_cast<std::uint64_t>(energies.total), std::bit_cast<std::uint64_t>(run.energies().total));
    EXPECT_EQ(run.step_record().steps(), steps);
}

INSTANTIATE_TEST_SUITE_P(Schemes, SnapshotRestore, testing::every_scheme_and_mode(), testing::scheme_case_name);

}  // namespace
}  // namespace sph
