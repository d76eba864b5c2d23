// Boxes other than the unit box: the walls, the cell grid and the initial blocks follow the `box`
// key. A wider box is the unit box, to the bit, until the fluid reaches where their walls differ.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "sph/io/run_config.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

Scene scene_of(std::vector<std::string> args) {
    args.insert(args.begin(), {"--case"});
    return load_run_config(args).scene;
}

double largest_x(const Simulation& simulation) {
    double most = 0.0;
    for (const double x : simulation.particles().x) most = std::max(most, x);
    return most;
}

TEST(Domain, AWiderBoxIsTheUnitBoxUntilTheFluidReachesItsRightWall) {
    SerialComm comm;
    Simulation unit(scene_of({"dam-break", "--T", "1"}), comm);
    Simulation wide(scene_of({"dam-break", "--T", "1", "--box", "0", "2", "0", "1"}), comm);
    EXPECT_EQ(unit.global_count(), wide.global_count());
    bool diverged = false;
    while (!unit.finished()) {
        unit.step();
        wide.step();
        const bool same = std::bit_cast<std::uint64_t>(unit.energies().total) ==
                          std::bit_cast<std::uint64_t>(wide.energies().total);
        if (!same) {
            // Only once the front has met the unit box's right wall line, at 1 - h.
            EXPECT_GE(largest_x(unit), 0.99 - 1e-12) << "diverged at t = " << unit.time();
            diverged = true;
            break;
        }
    }
    EXPECT_TRUE(diverged) << "the front never reached x = 0.99";
    // Beyond x = 1, in the wide box only.
    while (!wide.finished()) wide.step();
    EXPECT_GT(largest_x(wide), 1.0);
    EXPECT_LE(largest_x(wide), 2.0 - 0.01);
}

TEST(Domain, ATallBoxHasItsFloorAndCeilingWhereItSays) {
    // One particle dropped from 2.5 m in [0, 1] x [-1, 3]: it falls to the floor line y = -1 + h,
    // exactly as the discrete free fall says, and one thrown up meets the ceiling at 3 - h.
    SerialComm comm;
    Scene scene = scene_of({"one-particle", "--box", "0", "1", "-1", "3", "--point", "0.5", "2.5", "--T", "1.2"});
    Simulation falling(scene, comm);
    const double g = scene.params.g, dt = scene.params.dt, h = scene.params.h;
    long bounce = -1;
    while (!falling.finished()) {
        falling.step();
        if (falling.particles().vy[0] > 0) {
            bounce = falling.steps_done();
            EXPECT_EQ(falling.particles().y[0], -1.0 + h);
            break;
        }
    }
    // The discrete fall y_n = 2.5 - g dt^2 n^2 / 2 first goes below -1 + h at this step.
    const long expected = static_cast<long>(std::ceil(std::sqrt(2 * (2.5 - (-1.0 + h)) / g) / dt));
    EXPECT_EQ(bounce, expected);

    scene.particles.points = {{0.5, 2.9}};
    scene.particles.velocity = {0.0, 3.0};
    Simulation thrown(scene, comm);
    // At 2.99 m it still rises at 2.7 m/s: the ceiling turns it, not gravity.
    while (thrown.particles().vy[0] > 0 && thrown.steps_done() < 1000) thrown.step();
    EXPECT_EQ(thrown.particles().y[0], 3.0 - h);
    EXPECT_LT(thrown.particles().vy[0], -1.0);
}

TEST(Domain, AShiftedBoxShiftsTheRun) {
    // The dam break in [-1, 0] x [-0.5, 0.5] is the unit box's moved by (-1, -0.5), up to round-off
    // (differences of shifted coordinates round differently): positions within 1e-9 m at 0.05 s.
    SerialComm comm;
    Simulation unit(scene_of({"dam-break", "--T", "0.05"}), comm);
    Simulation moved(scene_of({"dam-break", "--T", "0.05", "--box", "-1", "0", "-0.5", "0.5", "--block", "-1", "-0.8",
                               "-0.5", "-0.3"}),
                     comm);
    while (!unit.finished()) {
        unit.step();
        moved.step();
    }
    const Particles a = unit.gather(), b = moved.gather();
    ASSERT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t id = 0; id < a.size(); ++id) {
        worst = std::max({worst, std::abs(b.x[id] + 1.0 - a.x[id]), std::abs(b.y[id] + 0.5 - a.y[id])});
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(unit.energies().kinetic, 0.0);
}

TEST(Domain, BoxesAndWhatLiesOutsideThemAreChecked) {
    const auto error_of = [](std::vector<std::string> args) {
        try {
            scene_of(std::move(args));
        } catch (const ConfigError& error) {
            return std::string(error.what());
        }
        return std::string();
    };
    EXPECT_NE(error_of({"dam-break", "--box", "1", "0", "0", "1"}).find("command line: --box: box needs finite X0 < X1"),
              std::string::npos);
    EXPECT_NE(error_of({"dam-break", "--box", "0", "1", "0"}).find("expected groups of 4 numbers"), std::string::npos);
    EXPECT_NE(error_of({"one-particle", "--box", "0", "0.4", "0", "1"}).find("lies outside the box [0, 0.4] x [0, 1]"),
              std::string::npos);
    // h must leave room between the walls of the narrower side.
    EXPECT_NE(error_of({"dam-break", "--box", "0", "1", "0", "0.015"}).find("h = 0.01 is impossible"),
              std::string::npos);
    EXPECT_EQ(error_of({"dam-break", "--box", "0", "1", "0", "0.5"}), "");
}

}  // namespace
}  // namespace sph
