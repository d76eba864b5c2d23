// Walls of dummy particles (boundary_particles.hpp): a lattice that completes the fluid's near
// every wall, a resting tank whose pressure is hydrostatic, free and no-slip walls that differ as
// they must, and the bits of one thread on several.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "sph/io/run_config.hpp"
#include "sph/model/boundary_particles.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

Scene with_dummy_walls(std::vector<std::string> extra) {
    std::vector<std::string> args = {"--case", "dam-break", "--model", "consistent", "--walls", "dummy-particles"};
    args.insert(args.end(), extra.begin(), extra.end());
    return load_run_config(args).scene;
}

TEST(BoundaryParticles, WithTheFluidsLatticeTheyFillTheSupportOfEveryParticleNearAWall) {
    // Brute force over the lattice of the spacing: every point within the support of a fluid
    // lattice point (x0 + i s, y0 + j s, 1 <= i, j <= n - 1) is either such a point or, on or
    // beyond a side, a wall particle; and no wall particle lies inside the box.
    const Domain box{0.0, 0.3, 0.0, 0.2};
    const double s = 0.01, support = 2.0 * 1.3 * s;
    const BoundaryParticles walls(box, s, support, false);
    EXPECT_EQ(walls.layers(), 3);
    std::set<std::pair<long, long>> wall_points;
    for (std::size_t w = 0; w < walls.size(); ++w) {
        const long i = std::lround((walls.x()[w] - box.x0) / s), j = std::lround((walls.y()[w] - box.y0) / s);
        EXPECT_NEAR(walls.x()[w], box.x0 + i * s, 1e-12);
        EXPECT_NEAR(walls.y()[w], box.y0 + j * s, 1e-12);
        EXPECT_TRUE(i <= 0 || i >= 30 || j <= 0 || j >= 20) << i << " " << j;
        EXPECT_TRUE(wall_points.insert({i, j}).second) << "twice: " << i << " " << j;
    }
    long missing = 0, checked = 0;
    for (long i = 1; i <= 29; ++i) {
        for (long j = 1; j <= 19; ++j) {
            for (long di = -3; di <= 3; ++di) {
                for (long dj = -3; dj <= 3; ++dj) {
                    if (std::hypot(di * s, dj * s) >= support) continue;
                    const long a = i + di, b = j + dj;
                    if (a >= 1 && a <= 29 && b >= 1 && b <= 19) continue;
                    ++checked;
                    if (!wall_points.count({a, b})) ++missing;
                }
            }
        }
    }
    EXPECT_GT(checked, 1000);
    EXPECT_EQ(missing, 0);
}

TEST(BoundaryParticles, ATankAtRestHoldsTheHydrostaticPressure) {
    // 0.3 m wide, 0.2 m deep, at water's viscosity. Continuity density starts it hydrostatic
    // (initial_densities); summation density from the lattice, whose acoustic breathing alpha = 0.1
    // damps within 2 s. Each row of particles (below the surface's two, where the kernel is cut
    // off) averages rho0 g (H - y), H the surface: the top row's height plus half a spacing.
    // Measured, the worst row: 0.55 % of rho0 g H with continuity density and delta = 0.1, 1.8 % with
    // summation. With the diffusion's hydrostatic part on c0 rather than the local sound speed the
    // continuity's was 1.0 %; started at rho0 as well, 1.6 %; with the summation's mass 4 %, and
    // without the hydrostatic part, 10 %.
    for (const std::string density : {"continuity", "summation"}) {
        SCOPED_TRACE(density);
        SerialComm comm;
        Simulation run(with_dummy_walls({"--box", "0", "0.3", "0", "0.5", "--block", "0", "0.3", "0", "0.2", "--noise",
                                         "0", "--mu", "0.001", "--alpha", "0.1", "--T", "2", "--density", density}),
                       comm);
        while (!run.finished()) run.step();
        const Particles& p = run.particles();
        double top = 0.0, fastest = 0.0;
        for (std::size_t k = 0; k < p.size(); ++k) {
            top = std::max(top, p.y[k]);
            fastest = std::max(fastest, std::hypot(p.vx[k], p.vy[k]));
        }
        const double s = 0.01, rho0 = 1000.0, g = 9.81, depth = top + 0.5 * s;
        std::map<long, std::pair<double, int>> rows;
        for (std::size_t k = 0; k < p.size(); ++k) {
            auto& row = rows[std::lround(p.y[k] / s)];
            row.first += p.p[k];
            ++row.second;
        }
        int compared = 0;
        for (const auto& [row, sum] : rows) {
            const double y = static_cast<double>(row) * s;
            if (y > depth - 2.5 * s) continue;
            EXPECT_NEAR(sum.first / sum.second, rho0 * g * (depth - y), 0.025 * rho0 * g * depth) << "y " << y;
            ++compared;
        }
        EXPECT_GE(compared, 16);
        // At rest: far below the speed of a fall from the surface.
        EXPECT_LT(fastest, 0.02 * std::sqrt(2.0 * g * depth));
        // The walls held the fluid: nothing reached the backstop half a spacing inside the box.
        for (std::size_t k = 0; k < p.size(); ++k) EXPECT_GT(p.y[k], 0.5 * s + 1e-9);
    }
}

double mean_x_velocity(const Simulation& run) {
    double sum = 0.0;
    for (const double v : run.particles().vx) sum += v;
    return sum / static_cast<double>(run.particles().size());
}

TEST(BoundaryParticles, NoSlipWallsBrakeASlidingLayerAndFreeSlipWallsDoNot) {
    // A layer 0.05 m deep sliding at 0.2 m/s over the floor, away from the side walls, with a
    // laminar viscosity (nu = 5e-4 m^2/s) and without gravity, which would spread it as a dam break.
    std::map<std::string, double> kept;
    for (const std::string slip : {"free-slip", "no-slip"}) {
        SerialComm comm;
        Simulation run(with_dummy_walls({"--block", "0.3", "0.6", "0", "0.05", "--noise", "0", "--velocity", "0.2", "0",
                                         "--mu", "0.5", "--T", "0.2", "--wall-slip", slip, "--terms", "pressure", "viscosity"}),
                       comm);
        while (!run.finished()) run.step();
        kept[slip] = mean_x_velocity(run) / 0.2;
    }
    // Free slip: only the artificial viscosity, with the walls at rest, takes a little (0.5 %).
    EXPECT_GT(kept["free-slip"], 0.99) << kept["free-slip"];
    // No slip: Stokes' first problem (Rayleigh 1911). The layer, 0.05 m between the wall surface
    // and its top, is deep enough to be a half space, and loses 2 sqrt(nu t / pi) / depth of its
    // mean velocity: 22.6 % (measured 20.3 %, with the boundary layer about a spacing thick).
    const double nu = 0.5 / 1000.0, t = 0.2, depth = 0.05;
    const double stokes = 2.0 * std::sqrt(nu * t / std::numbers::pi) / depth;
    EXPECT_NEAR(1.0 - kept["no-slip"], stokes, 0.2 * stokes) << kept["no-slip"];
}

TEST(BoundaryParticles, ThreadsKeepTheBitsOfOneThread) {
    const Scene scene = with_dummy_walls({"--mu", "0.001", "--T", "0.05", "--wall-slip", "no-slip", "--scheme",
                                          "second-order"});
    SerialComm one, three;
    Simulation serial(scene, one), threaded(scene, three, {.threads = 3, .minimum_share = 1});
    while (!serial.finished()) {
        serial.step();
        threaded.step();
        ASSERT_EQ(serial.energies().kinetic, threaded.energies().kinetic) << serial.steps_done();
        ASSERT_EQ(serial.energies().potential, threaded.energies().potential) << serial.steps_done();
    }
}

}  // namespace
}  // namespace sph
