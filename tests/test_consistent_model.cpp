// The consistent model (consistent_model.hpp) against what its parts must be: a kernel of unit
// integral whose gradient is its derivative, an equation of state whose stored energy is the
// integral of p / rho^2, a bulk at rest at rho0, pair forces that conserve momentum and angular
// momentum, and an inviscid run whose energy error falls as dt^2.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "sph/io/run_config.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/run/simulation.hpp"
#include "sph/study/study.hpp"

namespace sph {
namespace {

Scene consistent(const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--case", name, "--model", "consistent"};
    args.insert(args.end(), extra.begin(), extra.end());
    return load_run_config(args).scene;
}

// Composite Simpson's rule on n (even) intervals.
double simpson(const std::function<double(double)>& f, double a, double b, int n) {
    const double step = (b - a) / n;
    double sum = f(a) + f(b);
    for (int k = 1; k < n; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * f(a + k * step);
    return sum * step / 3.0;
}

TEST(ConsistentModel, TheWendlandKernelIntegratesToOneAndItsGradientIsItsDerivative) {
    for (const double support : {0.026, 0.3}) {
        const WendlandKernel kernel(support);
        const double integral =
            simpson([&](double r) { return kernel.value(r) * 2.0 * std::numbers::pi * r; }, 0.0, support, 2000);
        EXPECT_NEAR(integral, 1.0, 1e-12) << support;
        for (const double q : {0.05, 0.3, 0.5, 0.77, 0.99}) {
            const double r = q * support, step = 1e-6 * support;
            const double derivative = (kernel.value(r + step) - kernel.value(r - step)) / (2.0 * step);
            // grad_i W = -C (1 - q)^3 r_ij, whose length is dW/dr (negative: W falls with r).
            const double gradient = -kernel.gradient_coefficient * WendlandKernel::gradient_shape(q) * r;
            EXPECT_NEAR(gradient, derivative, 1e-7 * std::abs(derivative)) << support << " q " << q;
        }
        EXPECT_EQ(kernel.value(support), 0.0);
        EXPECT_EQ(kernel.value(1.5 * support), 0.0);
    }
}

TEST(ConsistentModel, TheLatticeMassIsNearRho0TimesTheSpacingSquared) {
    // The lattice sum of a kernel of unit integral is about 1 / s^2 when the support spans several
    // spacings; Wendland's C2 at 2.6 spacings overshoots it by 1.05 % (a known bias of the kernel's
    // density estimate, Dehnen & Aly 2012, section 5), which m = rho0 s^2 would leave as a pressure.
    const double spacing = 0.01, rho0 = 1000.0;
    const double mass = lattice_mass(WendlandKernel(2.0 * smoothing_per_spacing * spacing), spacing, rho0);
    EXPECT_NEAR(mass / (rho0 * spacing * spacing), 1.0 / 1.0105, 0.0005);
}

TEST(ConsistentModel, TaitsStoredEnergyIsTheIntegralOfPressureOverDensitySquared) {
    for (const double background : {0.0, 2.0e4}) {
        const TaitEquation tait(20.0, 1000.0, background);
        for (const double ratio : {0.9, 0.97, 1.0, 1.004, 1.03, 1.1}) {
            const double rho = ratio * 1000.0;
            const double integral =
                simpson([&](double r) { return tait.pressure(r) / (r * r); }, 1000.0, rho, 200000);
            EXPECT_NEAR(tait.elastic_energy(rho), integral, 1e-9 * (1.0 + std::abs(integral)))
                << "p_b " << background << " rho " << rho;
        }
        // Held at 0 from below: a thinner fluid pulls nothing.
        EXPECT_EQ(TaitEquation(20.0, 1000.0, 0.0).pressure(900.0), 0.0);
    }
}

TEST(ConsistentModel, ABulkOnTheLatticeStartsAtRho0) {
    // A block far from every wall, no gravity. By the kernel sum, a particle with a full
    // neighbourhood has rho0; by continuity every particle starts there, the block's edges too.
    SerialComm comm;
    const std::vector<std::string> block = {"--block", "0.3", "0.6", "0.3", "0.6", "--noise", "0",
                                            "--terms", "pressure", "--walls", "none"};
    std::vector<std::string> summation = block;
    summation.insert(summation.end(), {"--density", "summation"});
    const Simulation continuity(consistent("dam-break", block), comm);
    for (const double rho : continuity.particles().rho) EXPECT_EQ(rho, 1000.0);
    const Simulation run(consistent("dam-break", summation), comm);
    const Particles& p = run.particles();
    int inner = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const bool deep = std::abs(p.x[k] - 0.45) < 0.1 && std::abs(p.y[k] - 0.45) < 0.1;
        if (!deep) continue;
        ++inner;
        EXPECT_NEAR(p.rho[k], 1000.0, 1e-9) << p.x[k] << " " << p.y[k];
        EXPECT_NEAR(p.p[k], 0.0, 1e-5);
    }
    EXPECT_GT(inner, 300);
}

TEST(ConsistentModel, AFluidOnTheFloorStartsHydrostaticAndOneInTheAirAtRest) {
    // A pool 0.1 m deep on the floor and a block in the air above it, the gap between them
    // larger than the spacing: the pool's particles start at rho0 g (H - y), H its top row plus half
    // a spacing, the block's at rho0 (and p = 0).
    SerialComm comm;
    const Scene scene = consistent("dam-break", {"--walls", "dummy-particles", "--box", "0 0.3 0 0.5", "--block",
                                                 "0 0.3 0 0.1", "--block", "0.1 0.2 0.2 0.3", "--noise", "0"});
    const Simulation run(scene, comm);
    const Particles& p = run.particles();
    const double rho0 = 1000.0, g = 9.81, surface = 0.1 + 0.005;
    int pool = 0, block = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (p.y[k] < 0.15) {
            ++pool;
            EXPECT_NEAR(p.p[k], rho0 * g * (surface - p.y[k]), 1e-9 * rho0 * g * surface) << p.x[k] << " " << p.y[k];
        } else {
            ++block;
            EXPECT_EQ(p.rho[k], rho0);
            EXPECT_EQ(p.p[k], 0.0);
        }
    }
    EXPECT_EQ(pool, 29 * 10);    // x = 0.01 to 0.29 (the block's right side is the wall), y = 0.01 to 0.1
    EXPECT_EQ(block, 11 * 11);   // 0.1 to 0.2 by 0.2 to 0.3, both ends
}

// Sum of m v and of m (x v_y - y v_x) over the particles.
struct Momenta {
    double x = 0.0, y = 0.0, angular = 0.0, scale = 0.0;
};
Momenta momenta_of(const Simulation& run) {
    const Particles& p = run.particles();
    Momenta total;
    for (std::size_t k = 0; k < p.size(); ++k) {
        total.x += run.mass() * p.vx[k];
        total.y += run.mass() * p.vy[k];
        total.angular += run.mass() * (p.x[k] * p.vy[k] - p.y[k] * p.vx[k]);
        total.scale += run.mass() * std::hypot(p.vx[k], p.vy[k]);
    }
    return total;
}

TEST(ConsistentModel, ThePairTermsConserveMomentumAndTheCentralOnesAngularMomentum) {
    // A noisy drop thrown and spun in free space, whose summation density is uneven (the
    // continuity density starts it at rest). Every pair gives its particles opposite forces,
    // so the momentum keeps its value; the pressure and the artificial viscosity act along the
    // line of the pair, so the angular momentum too (the laminar viscosity acts along v_ij and does not).
    for (const std::string terms : {"pressure", "pressure viscosity"}) {
        SerialComm comm;
        Simulation run(consistent("droplet", {"--density", "summation", "--walls", "none", "--terms", terms, "--mu",
                                              "0.05", "--alpha", "0.5",
                                              "--noise", "0.3", "--velocity", "0.3", "0.2", "--c0", "20",
                                              "--T", "0.02"}),
                       comm);
        const Momenta before = momenta_of(run);
        while (!run.finished()) run.step();
        const Momenta after = momenta_of(run);
        // The pressure of the noisy start set the particles moving: a scale for the errors.
        EXPECT_GT(after.scale, 1.05 * before.scale) << terms;
        EXPECT_NEAR(after.x, before.x, 1e-13 * after.scale) << terms;
        EXPECT_NEAR(after.y, before.y, 1e-13 * after.scale) << terms;
        if (terms == "pressure") {
            EXPECT_NEAR(after.angular, before.angular, 1e-13 * after.scale) << terms;
        }
    }
}

TEST(ConsistentModel, AnInviscidRunConservesEnergyToSecondOrderInDt) {
    // The run of docs/accuracy.md (study::inviscid_energy_error): a noisy drop in free space.
    const double coarse = study::inviscid_energy_error(1e-4).largest_error;
    const double middle = study::inviscid_energy_error(5e-5).largest_error;
    const study::InviscidEnergy finest = study::inviscid_energy_error(2.5e-5);
    const double fine = finest.largest_error;
    // Halving dt divides the error by about 4 (measured: 0.057, 0.0144, 0.0036 J/m, of an
    // elastic energy of 13 J/m that the noisy start stores and the run turns into motion).
    EXPECT_LT(fine, 5e-4 * finest.initial);
    EXPECT_GT(coarse / middle, 3.4) << coarse << " " << middle;
    EXPECT_GT(middle / fine, 3.4) << middle << " " << fine;
    EXPECT_LT(coarse / middle, 4.6) << coarse << " " << middle;
    EXPECT_LT(middle / fine, 4.6) << middle << " " << fine;
}

// One particle's state after a step: positions and velocities after it, the density of its start
// (Simulation::particles) and the density offset after it.
struct ParticleState {
    double x, y, vx, vy, rho, offset;
};
std::map<std::int64_t, ParticleState> by_id(const Simulation& run) {
    std::map<std::int64_t, ParticleState> states;
    const Particles& p = run.particles();
    for (std::size_t k = 0; k < p.size(); ++k) {
        states[p.id[k]] = {p.x[k], p.y[k], p.vx[k], p.vy[k], p.rho[k], p.rho_offset[k]};
    }
    return states;
}

TEST(ConsistentModel, TheContinuityDensityChangesAtTheRateOfTheContinuityEquation) {
    // Without the diffusion, a particle's density changes over a step by the continuity equation's
    // rate sum_j m v_ij . grad_i W integrated along the straight paths of the step. By brute force
    // over every pair, with the midpoint rule: agreement to O(dt^2) of the change. The dam break at
    // 0.1 s is collapsing; particles that the walls' clamp moved, and their partners, are left out.
    SerialComm comm;
    Simulation run(consistent("dam-break", {"--delta", "0", "--T", "1"}), comm);
    while (run.time() < 0.1) run.step();
    const auto start = by_id(run);
    run.step();
    const auto end = by_id(run);  // x^(n+1), v^(n+1/2), rho^n
    run.step();
    const auto next = by_id(run);  // rho^(n+1)
    const double dt = run.params().dt, mass = run.mass();
    const WendlandKernel kernel(support_radius(run.scene()));
    const Domain& box = run.scene().box;
    const double line = run.params().h;  // the clamp's lines lie h inside the box
    const auto clamped = [&](const ParticleState& s) {
        return s.x == box.x0 + line || s.x == box.x1 - line || s.y == box.y0 + line || s.y == box.y1 - line;
    };
    int compared = 0;
    double largest_change = 0.0, largest_error = 0.0;
    for (const auto& [id, after] : end) {
        const ParticleState& before = start.at(id);
        const double xi = 0.5 * (before.x + after.x), yi = 0.5 * (before.y + after.y);
        double rate = 0.0;
        bool near_clamp = clamped(after);
        for (const auto& [other, there] : end) {
            if (other == id) continue;
            const ParticleState& was = start.at(other);
            const double dx = xi - 0.5 * (was.x + there.x), dy = yi - 0.5 * (was.y + there.y);
            const double r = std::hypot(dx, dy);
            if (r >= kernel.h) continue;
            near_clamp = near_clamp || clamped(there);
            const double q = r / kernel.h;
            rate -= mass * kernel.gradient_coefficient * std::pow(1.0 - q, 3) *
                    ((after.vx - there.vx) * dx + (after.vy - there.vy) * dy);
        }
        if (near_clamp) continue;
        const double change = next.at(id).rho - after.rho;
        largest_change = std::max(largest_change, std::abs(change));
        largest_error = std::max(largest_error, std::abs(change - rate * dt));
        ++compared;
    }
    EXPECT_GT(compared, 200);
    EXPECT_GT(largest_change, 1e-3);  // kg/m^3 in a step: the column is moving
    // Measured: 2.1e-7 of a largest change of 0.41 kg/m^3 (265 particles compared).
    EXPECT_LT(largest_error, 1e-5 * largest_change) << largest_error << " of " << largest_change;
}

TEST(ConsistentModel, TheDensityDiffusionMovesDensityAndKeepsTheVolume) {
    // The delta term gives j exactly the opposite of what it gives i, weighted by the volumes:
    // sum_i (m / rho_i) drho_i/dt = 0. Over one step of the collapsing dam break (clamp walls, so
    // that every pair is of the fluid), the change of the offsets.
    SerialComm comm;
    Simulation run(consistent("dam-break", {"--T", "1"}), comm);
    while (run.time() < 0.1) run.step();
    const auto start = by_id(run);
    run.step();
    const auto end = by_id(run);  // rho^n, offsets after step n
    double volume_change = 0.0, moved = 0.0;
    for (const auto& [id, after] : end) {
        const double change = run.mass() / after.rho * (after.offset - start.at(id).offset);
        volume_change += change;
        moved += std::abs(change);
    }
    EXPECT_GT(moved, 1e-9);
    // Measured: 5.0e-18 of 1.4e-3 m^2 moved.
    EXPECT_LT(std::abs(volume_change), 1e-12 * moved) << volume_change << " of " << moved;
}

TEST(ConsistentModel, TheSoundSpeedIsTenTimesTheFallsSpeed) {
    // The dam break's highest particle is at 0.2 m, the floor's wall line at h = 0.01 m.
    const Scene scene = consistent("dam-break", {"--noise", "0"});
    EXPECT_NEAR(scene.consistent.c0, 10.0 * std::sqrt(2.0 * 9.81 * 0.19), 1e-9);
    EXPECT_EQ(consistent("dam-break", {"--c0", "33"}).consistent.c0, 33.0);
}

}  // namespace
}  // namespace sph
