// Energies of the four validation scenes against an independent all-pairs implementation of the
// model (tests/data/reference_validation_energies.txt), every 50 steps to T = 0.5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "energy_table.hpp"
#include "sph/io/run_config.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

using testing::EnergyRow;

TEST(Regression, ValidationScenesMatchTheIndependentImplementation) {
    const auto scenes =
        testing::read_energy_table(std::string(SPH_TEST_DATA_DIR) + "/reference_validation_energies.txt");
    ASSERT_EQ(scenes.size(), 4u);
    double worst = 0.0;
    for (const auto& [name, rows] : scenes) {
        SerialComm comm;
        Simulation simulation(load_run_config({"--case", name, "--T", "0.5"}).scene, comm);
        std::size_t next = 0;
        while (!simulation.finished() && next < rows.size()) {
            simulation.step();
            if (simulation.steps_done() != rows[next].step) continue;
            const EnergyRow& want = rows[next++];
            const Energies& got = simulation.energies();
            // They agree to 8.5e-16 relative (the summation orders differ): 1e-13 holds them to
            // the last digits while leaving room for the round-off of 10,000 steps.
            EXPECT_NEAR(got.kinetic, want.kinetic, 1e-13 * std::abs(want.kinetic)) << name << " step " << want.step;
            EXPECT_NEAR(got.potential, want.potential, 1e-13 * std::abs(want.potential))
                << name << " step " << want.step;
            EXPECT_NEAR(got.total, want.total, 1e-13 * std::abs(want.total)) << name << " step " << want.step;
            worst = std::max({worst, std::abs(got.kinetic - want.kinetic) / std::abs(want.kinetic),
                              std::abs(got.potential - want.potential) / std::abs(want.potential)});
        }
        EXPECT_EQ(next, rows.size()) << name;
    }
    RecordProperty("largest_relative_difference", std::to_string(worst));
    std::printf("largest relative difference from the independent implementation: %.3g\n", worst);
}

}  // namespace
}  // namespace sph
