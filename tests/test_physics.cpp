// The facts of model.md a run must show: self density and mass rescaling, the exact discrete free
// fall and the bounce, mirror symmetry, momentum conservation of the pair terms.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

#include "oracle.hpp"
#include "sph/io/run_config.hpp"
#include "sph/model/integrator.hpp"
#include "sph/run/simulation.hpp"

namespace sph {
namespace {

Scene coursework(const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--case", name};
    args.insert(args.end(), extra.begin(), extra.end());
    return load_run_config(args).scene;
}

// The state of one particle, found by id (the arrays are in cell order).
struct Body {
    double x, y, vx, vy;
};
Body body(const Simulation& simulation, std::int64_t id) {
    const Particles& p = simulation.particles();
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (p.id[k] == id) return {p.x[k], p.y[k], p.vx[k], p.vy[k]};
    }
    ADD_FAILURE() << "no particle with id " << id;
    return {};
}

TEST(Physics, NoiseFreeGridHasTheSelfDensityAndMass) {
    for (const std::string name : {"dam-break", "block-drop", "droplet"}) {
        SerialComm comm;
        Simulation simulation(coursework(name, {"--noise", "0"}), comm);
        const double h = simulation.params().h, rho0 = simulation.params().rho0;
        EXPECT_NEAR(simulation.mass(), std::numbers::pi * h * h * rho0 / 4, 1e-15) << name;
        for (std::size_t i = 0; i < simulation.particles().size(); ++i) {
            EXPECT_NEAR(simulation.particles().rho[i], rho0, 1e-10) << name;
            EXPECT_NEAR(simulation.particles().p[i], 0.0, 1e-6) << name;
        }
    }
}

TEST(Physics, MassRescalingGivesTheRestDensityOnAverage) {
    // With noise the densities vary, but m = N rho0 / sum(rho at m = 1) makes their mean rho0.
    SerialComm comm;
    Simulation simulation(coursework("dam-break"), comm);
    double sum = 0.0;
    for (const double rho : simulation.particles().rho) sum += rho;
    EXPECT_NEAR(sum / static_cast<double>(simulation.particles().size()), simulation.params().rho0, 1e-9);
}

TEST(Physics, OneParticleFallsExactlyAsTheDiscreteSolutionUntilItBounces) {
    SerialComm comm;
    Simulation simulation(coursework("one-particle"), comm);
    const double g = simulation.params().g, dt = simulation.params().dt, h = simulation.params().h;
    const double y0 = 0.5;
    long bounce_step = -1;
    for (long n = 0; n < 4000; ++n) {
        const double v_incoming = body(simulation, 0).vy - (n == 0 ? 0.5 : 1.0) * g * dt;
        simulation.step();
        const Body b = body(simulation, 0);
        const double y_exact = y0 - g * dt * dt * static_cast<double>(n + 1) * static_cast<double>(n + 1) / 2;
        if (y_exact < h) {
            // The bounce: put back on the wall line, velocity -e times the incoming one.
            EXPECT_EQ(b.y, h);
            EXPECT_DOUBLE_EQ(b.vy, -simulation.params().e * v_incoming);
            EXPECT_GT(b.vy, 0.0);
            bounce_step = n + 1;
            break;
        }
        // Exact up to the round-off of n additions.
        const double round_off = 1e-16 * static_cast<double>(n + 1);
        ASSERT_NEAR(b.y, y_exact, round_off) << "step " << n + 1;
        ASSERT_NEAR(b.vy, -g * dt * (static_cast<double>(n) + 0.5), round_off * g * dt * n) << "step " << n + 1;
        ASSERT_EQ(b.x, 0.5);
        ASSERT_EQ(b.vx, 0.0);
    }
    // sqrt(2 (0.5 - 0.01) / g) / dt = 3160.6 steps
    EXPECT_EQ(bounce_step, 3161);
}

TEST(Physics, ApproachWallsReverseWithoutMovingTheParticle) {
    // The original report's variant: within h of the floor and moving down, the particle's velocity
    // is reversed and damped before the position update; the position is not clamped.
    Scene scene = coursework("one-particle", {"--walls", "approach"});
    scene.particles.points = {{0.5, 0.009}};
    scene.particles.velocity = {0.0, -0.1};
    SerialComm comm;
    Simulation simulation(scene, comm);
    simulation.step();
    const Body b = body(simulation, 0);
    const double dt = scene.params.dt, g = scene.params.g;
    const double v_reflected = -scene.params.e * (-0.1 - 0.5 * g * dt);
    EXPECT_DOUBLE_EQ(b.vy, v_reflected);
    EXPECT_DOUBLE_EQ(b.y, 0.009 + v_reflected * dt);  // still below h: not put back on the wall
}

TEST(Physics, WallsOnSharesOfThreadsGiveTheBitsOfOnePass) {
    // Many particles beyond every wall line, each variant of the walls: on 1 thread and on shares
    // of 3 threads (as small as 1 particle), the same positions, velocities and removed energy,
    // to the bit (the removed energy is an exact sum, merged from the shares).
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> u(-0.2, 1.2), w(-3.0, 3.0);
    Particles start;
    start.resize(5000);
    for (std::size_t i = 0; i < start.size(); ++i) {
        start.x[i] = u(random), start.y[i] = u(random), start.vx[i] = w(random), start.vy[i] = w(random);
        start.ax[i] = w(random), start.ay[i] = w(random);
    }
    std::vector<std::uint8_t> counted(start.size());
    for (std::size_t i = 0; i < counted.size(); ++i) counted[i] = i % 7 != 0;
    for (const WallMode mode : {WallMode::clamp, WallMode::approach}) {
        for (const bool reflect : {false, true}) {
            const Walls walls{mode, Domain{}, 0.01, 0.5, reflect};
            Particles one = start, many = start;
            ExactSum removed_one, removed_many;
            walls.before_drift(one, removed_one, &counted);
            walls.after_drift(one, 1e-3, removed_one, &counted);
            const Threading shares{.threads = 3, .minimum_share = 1};
            walls.before_drift(many, removed_many, &counted, shares);
            walls.after_drift(many, 1e-3, removed_many, &counted, shares);
            EXPECT_GT(removed_one.value(), 0.0);
            EXPECT_EQ(removed_many.value(), removed_one.value());
            EXPECT_EQ(removed_many.limbs(), removed_one.limbs());
            EXPECT_EQ(many.x, one.x);
            EXPECT_EQ(many.y, one.y);
            EXPECT_EQ(many.vx, one.vx);
            EXPECT_EQ(many.vy, one.vy);
        }
    }
}

TEST(Physics, ClampWallsPutBackJustTheParticlesBeyondTheirLinesAsOneAtATimeWould) {
    // Few particles beyond a line, scattered among many inside it (the walls look at blocks of
    // particles and visit only the blocks with a hit), a NaN among them, on 1 thread and on shares
    // of 3 threads whose ends are not those of the blocks: against the clamp written out for each
    // particle on its own.
    std::mt19937_64 random(9);
    std::uniform_real_distribution<double> inside(0.05, 0.95), beyond(-0.1, 0.009), w(-3.0, 3.0);
    std::uniform_int_distribution<std::size_t> pick(0, 1002);
    Particles start;
    start.resize(1003);
    for (std::size_t i = 0; i < start.size(); ++i) {
        start.x[i] = inside(random), start.y[i] = inside(random), start.vx[i] = w(random), start.vy[i] = w(random);
    }
    for (int hit = 0; hit < 40; ++hit) {
        const double depth = beyond(random);
        std::vector<double>& axis = hit % 2 == 0 ? start.x : start.y;
        axis[pick(random)] = hit % 4 < 2 ? depth : 1.0 - depth;
    }
    start.x[501] = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::uint8_t> counted(start.size());
    for (std::size_t i = 0; i < counted.size(); ++i) counted[i] = i % 5 != 0;

    const double h = 0.01, e = 0.5, low = h, high = 1.0 - h;
    Particles expected = start;
    ExactSum expected_removed;
    const auto clamp = [&](double& position, double& velocity, std::size_t i) {
        if (!(position < low) && !(position > high)) return;
        const double u = velocity;
        position = position < low ? low : high;
        velocity = -e * u;
        if (counted[i]) expected_removed.add((1.0 - e * e) * u * u);
    };
    for (std::size_t i = 0; i < start.size(); ++i) clamp(expected.x[i], expected.vx[i], i);
    for (std::size_t i = 0; i < start.size(); ++i) clamp(expected.y[i], expected.vy[i], i);

    const Walls walls{WallMode::clamp, Domain{}, h, e, false};
    for (const std::size_t threads : {1u, 3u}) {
        Particles particles = start;
        ExactSum removed;
        walls.after_drift(particles, 1e-3, removed, &counted, Threading{.threads = threads, .minimum_share = 1});
        EXPECT_GT(removed.value(), 0.0);
        EXPECT_EQ(removed.limbs(), expected_removed.limbs()) << threads << " threads";
        for (std::size_t i = 0; i < start.size(); ++i) {
            EXPECT_EQ(std::bit_cast<std::uint64_t>(particles.x[i]), std::bit_cast<std::uint64_t>(expected.x[i])) << i;
            EXPECT_EQ(particles.y[i], expected.y[i]) << i;
            EXPECT_EQ(particles.vx[i], expected.vx[i]) << i;
            EXPECT_EQ(particles.vy[i], expected.vy[i]) << i;
        }
    }
}

TEST(Physics, TwoParticlesStayOnTheirVerticalLineAndThePressureBouncesTheUpperOne) {
    // The upper particle falls from 0.5 m onto the one resting on the floor. The pressure force
    // turns it before it reaches the floor and throws it back up higher than the floor could: a
    // wall bounce with e = 0.5 keeps a quarter of the fall, 0.01 + 0.49 / 4 = 0.1325 m at most.
    SerialComm comm;
    Simulation simulation(coursework("two-particles", {"--T", "1"}), comm);
    const double h = simulation.params().h;
    double lowest = 1.0, highest_after = 0.0;
    while (!simulation.finished()) {
        simulation.step();
        const double y = body(simulation, 0).y;
        if (y < lowest) {
            lowest = y;
            highest_after = 0.0;
        }
        highest_after = std::max(highest_after, y);
        for (const std::int64_t id : {0, 1}) {
            ASSERT_EQ(body(simulation, id).x, 0.5);
            ASSERT_EQ(body(simulation, id).vx, 0.0);
        }
    }
    EXPECT_EQ(body(simulation, 1).y, h);            // the lower one never left the floor
    EXPECT_GT(lowest, h);                            // the upper one never reached it,
    EXPECT_LT(lowest - h, h);                        // coming within the kernel's reach,
    EXPECT_GT(highest_after, 0.3);                   // and went back up beyond any wall bounce
}

TEST(Physics, ThreeParticlesKeepTheirMirrorSymmetry) {
    SerialComm comm;
    Simulation simulation(coursework("three-particles", {"--T", "2"}), comm);
    double largest_motion = 0.0;
    while (!simulation.finished()) {
        simulation.step();
        const Body left = body(simulation, 1), right = body(simulation, 2), top = body(simulation, 0);
        // 0.495 and 0.505 are not exact mirror images in binary: that 1e-17 seed grows slowly.
        ASSERT_NEAR(left.x - 0.5, 0.5 - right.x, 1e-10) << "step " << simulation.steps_done();
        ASSERT_NEAR(left.y, right.y, 1e-10);
        ASSERT_NEAR(left.vx, -right.vx, 1e-9);
        ASSERT_NEAR(top.x, 0.5, 1e-10);
        largest_motion = std::max(largest_motion, std::abs(left.x - 0.495));
    }
    EXPECT_GT(largest_motion, 1e-3);  // the pair was pushed apart: the symmetry was under load
}

TEST(Physics, PairForcesConserveMomentum) {
    // A random cloud with walls and gravity off: sum of m a_i vanishes (Newton's third law of the
    // pair terms), and total momentum stays constant over many steps.
    Scene scene = coursework("dam-break", {"--walls", "none", "--terms", "pressure", "viscosity"});
    scene.particles.blocks.clear();
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> u(0.45, 0.55), v(-0.5, 0.5);
    for (int i = 0; i < 400; ++i) scene.particles.points.push_back({u(random), u(random)});
    scene.particles.velocity = {0.3, -0.2};
    SerialComm comm;
    Simulation simulation(scene, comm);
    const auto momentum = [&] {
        std::array<double, 2> sum = {0.0, 0.0};
        const Particles& p = simulation.particles();
        for (std::size_t i = 0; i < p.size(); ++i) {
            sum[0] += simulation.mass() * p.vx[i];
            sum[1] += simulation.mass() * p.vy[i];
        }
        return sum;
    };
    const auto before = momentum();
    double force_scale = 0.0;
    for (int s = 0; s < 200; ++s) {
        simulation.step();
        const Particles& p = simulation.particles();
        double fx = 0.0, fy = 0.0, magnitude = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            fx += simulation.mass() * p.ax[i];
            fy += simulation.mass() * p.ay[i];
            magnitude += simulation.mass() * std::hypot(p.ax[i], p.ay[i]);
        }
        ASSERT_GT(magnitude, 0.0);
        ASSERT_LT(std::hypot(fx, fy), 1e-12 * magnitude) << "step " << s;
        force_scale = std::max(force_scale, magnitude);
    }
    const auto after = momentum();
    EXPECT_NEAR(after[0], before[0], 1e-12 * force_scale);
    EXPECT_NEAR(after[1], before[1], 1e-12 * force_scale);
    EXPECT_GT(force_scale, 1.0);  // the cloud was compressed: forces were far from zero
}

TEST(Physics, EnergyIsConservedAwayFromWallsAndLostAtThem) {
    // One particle in free fall: until the floor, total energy changes only by the half-step offset
    // of the leap-frog velocities; the first bounce (e = 0.5) removes three quarters of E_k.
    SerialComm comm;
    Simulation simulation(coursework("one-particle", {"--T", "0.5"}), comm);
    const double e0 = simulation.energies().total;
    while (simulation.time() < 0.3) simulation.step();
    EXPECT_NEAR(simulation.energies().total, e0, 1e-3 * e0);
    while (!simulation.finished()) simulation.step();
    EXPECT_LT(simulation.energies().total, 0.9 * e0);
}

}  // namespace
}  // namespace sph
