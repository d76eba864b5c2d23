// The grid code's energies of the dam break, the block drop and the droplet against the all-pairs
// oracle run (tests/data/oracle_energies.txt, made by make_oracle_references.cpp), every 10 steps
// to T = 0.1. The two differ only in summation order, so they agree to round-off; T = 0.1 ends
// before the flows turn chaotic and that round-off grows without bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "energy_table.hpp"
#include "sph/io/run_config.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

using testing::EnergyRow;

double relative(double got, double want) {
    return std::abs(got - want) / std::abs(want);
}

TEST(OracleReferences, GridCodeMatchesTheAllPairsRunToT01) {
    // Measured, the largest relative differences over the 101 lines of each scene, E_k / E_p / E_t.
    // Release build (x86-64, no FMA): dam-break 6.6e-16 / 2.2e-16 / 2.5e-16, block-drop
    // 2.2e-16 / 1.4e-16 / 2.5e-16, droplet 2.2e-16 / 1.8e-16 / 1.7e-16, one or two ulps. The same
    // with -march=native (FMA contracted in the grid code only): dam-break 1.0e-14 / 2.9e-16 /
    // 2.5e-15, the others unchanged. The dam break is turning chaotic by T = 0.1: its E_k
    // difference doubles every 50 steps from step 850 on (its velocities differ by 2e-13 m/s at
    // step 1000 even without FMA). 1e-13, ten times the worst, leaves room for other compilers'
    // round-off and still catches a viscous coefficient off by 1e-6 relative.
    const double tolerance = 1e-13;
    const auto scenes = testing::read_energy_table(std::string(SPH_TEST_DATA_DIR) + "/oracle_energies.txt");
    ASSERT_EQ(scenes.size(), 3u);
    for (const auto& [name, rows] : scenes) {
        SerialComm comm;
        Simulation simulation(load_run_config({"--case", name, "--T", "0.1"}).scene, comm);
        double worst_kinetic = 0.0, worst_potential = 0.0, worst_total = 0.0;
        for (const EnergyRow& want : rows) {
            while (simulation.steps_done() < want.step && !simulation.finished()) simulation.step();
            ASSERT_EQ(simulation.steps_done(), want.step) << name;
            const Energies& got = simulation.energies();
            EXPECT_NEAR(got.kinetic, want.kinetic, tolerance * std::abs(want.kinetic)) << name << " step " << want.step;
            EXPECT_NEAR(got.potential, want.potential, tolerance * std::abs(want.potential))
                << name << " step " << want.step;
            EXPECT_NEAR(got.total, want.total, tolerance * std::abs(want.total)) << name << " step " << want.step;
            // E_k is exactly 0 at step 0 (the fluid starts at rest): no relative difference there.
            if (want.kinetic != 0) worst_kinetic = std::max(worst_kinetic, relative(got.kinetic, want.kinetic));
            worst_potential = std::max(worst_potential, relative(got.potential, want.potential));
            worst_total = std::max(worst_total, relative(got.total, want.total));
        }
        EXPECT_EQ(rows.back().step, 1000) << name << ": the file should reach T = 0.1";
        RecordProperty(name + "_largest_relative_difference",
                       std::to_string(std::max({worst_kinetic, worst_potential, worst_total})));
        std::printf("%s: largest relative difference from the oracle: E_k %.3g, E_p %.3g, E_t %.3g\n", name.c_str(),
                    worst_kinetic, worst_potential, worst_total);
    }
}

}  // namespace
}  // namespace sph
