// The stability guard's surveys against sums and maxima computed here, and its verdicts on states
// made to break each check; the diagnosis names the particle that broke it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "sph/io/run_config.hpp"
#include "sph/run/run_tally.hpp"
#include "sph/run/simulation.hpp"
#include "sph/run/stability_guard.hpp"

namespace sph {
namespace {

Particles three_particles() {
    Particles p;
    p.resize(3);
    p.x = {0.2, 0.5, 0.8};
    p.y = {0.1, 0.4, 0.7};
    p.vx = {1.0, -2.0, 0.5};
    p.vy = {0.0, 2.0, -0.5};
    p.rho = {1000.0, 1200.0, 900.0};
    p.ax = {0.0, 30.0, -4.0};
    p.ay = {-9.81, 40.0, 0.0};
    p.id = {0, 1, 2};
    return p;
}

TEST(StabilityGuard, SurveysMeasureWhatTheirFormulasSay) {
    SerialComm comm;
    const Particles p = three_particles();
    const std::vector<std::uint8_t> all(3, 1), first_two = {1, 1, 0};
    const MotionSurvey motion = survey_motion(p, all, 0.5, 9.81, comm);
    EXPECT_DOUBLE_EQ(motion.energies.kinetic, 0.5 * 0.5 * (1.0 + 8.0 + 0.5));
    EXPECT_DOUBLE_EQ(motion.energies.potential, 0.5 * 9.81 * (0.1 + 0.4 + 0.7));
    EXPECT_DOUBLE_EQ(motion.energies.total, motion.energies.kinetic + motion.energies.potential);
    EXPECT_DOUBLE_EQ(motion.max_speed, std::sqrt(8.0));
    EXPECT_FALSE(motion.non_finite);
    // Only the slots marked as owned count.
    EXPECT_DOUBLE_EQ(survey_motion(p, first_two, 0.5, 9.81, comm).energies.potential, 0.5 * 9.81 * (0.1 + 0.4));

    const ForceSurvey forces = survey_forces(p, all, 1000.0, comm);
    EXPECT_DOUBLE_EQ(forces.max_acceleration, 50.0);
    EXPECT_EQ(forces.max_density, 1200.0);
    EXPECT_EQ(forces.min_density, 900.0);
    EXPECT_EQ(forces.deviation_units,
              static_cast<std::int64_t>(0.2 * 0x1p30) + static_cast<std::int64_t>(0.1 * 0x1p30));
}

TEST(StabilityGuard, TheElasticEnergyIsTheWorkOfCompressionByTheEquationOfState) {
    // The stored energy per unit mass of p = k (rho - rho0) is the integral of p / rho^2 from
    // rho0 to rho, here by the midpoint rule in long double, owned slots only.
    SerialComm comm;
    const Particles p = three_particles();
    Scene scene;
    scene.params.k = 2000.0;
    const double mass = 0.5;
    long double expected = 0;
    for (const double rho : {1000.0L, 1200.0L}) {
        const int pieces = 200000;
        const long double width = (rho - 1000.0L) / pieces;
        for (int i = 0; i < pieces; ++i) {
            const long double r = 1000.0L + (i + 0.5L) * width;
            expected += 2000.0L * (r - 1000.0L) / (r * r) * width;
        }
    }
    expected *= mass;
    const std::vector<std::uint8_t> first_two = {1, 1, 0};
    EXPECT_NEAR(elastic_energy(p, first_two, mass, scene, comm), static_cast<double>(expected),
                1e-9 * static_cast<double>(expected));
    scene.terms = {Term::gravity};
    EXPECT_EQ(elastic_energy(p, first_two, mass, scene, comm), 0.0) << "no pressure, nothing stored";
}

TEST(RunTally, ProxiesAreTheExactMeansAndMaximaOfTheSurveys) {
    // Two surveys of three particles each: deviations 0.2, 0.1, 0 and 0.5, 0.25, 0.25 of rho0.
    SerialComm comm;
    RunTally tally;
    ForceSurvey first;
    first.deviation_units = static_cast<std::int64_t>(0.3 * 0x1p30);
    first.max_density = 1200.0;
    first.min_density = 900.0;
    ForceSurvey second = first;
    second.deviation_units = static_cast<std::int64_t>(1.0 * 0x1p30);
    second.max_density = 1500.0;
    second.min_density = 750.0;
    tally.add(first, 1000.0);
    tally.add(second, 1000.0);
    MotionSurvey motion;
    motion.max_speed = 2.5;
    tally.add(motion);
    tally.wall_removed.add(4.0);
    const ErrorProxies proxies = tally.proxies(comm, 3, 2, 0.5);
    EXPECT_NEAR(proxies.mean_density_deviation, 1.3 / 6.0, 1e-9);  // units of 2^-30 truncate
    EXPECT_EQ(proxies.max_density_deviation, 0.5);
    EXPECT_EQ(proxies.max_density, 1500.0);
    EXPECT_EQ(proxies.max_speed, 2.5);
    EXPECT_EQ(proxies.wall_energy_removed, 0.5 * 0.5 * 4.0);
}

TEST(StabilityGuard, EachCheckFiresOnTheStateThatBreaksIt) {
    SerialComm comm;
    Scene scene;  // reference speed sqrt(2000) = 44.7 m/s; blow-up at 3 x that, and at 50 rho0
    StabilityGuard guard(scene, 10.0);
    Particles p = three_particles();
    const std::vector<std::uint8_t> all(3, 1);
    EXPECT_FALSE(guard.check_motion(survey_motion(p, all, 1.0, 9.81, comm)));

    Particles fast = p;
    fast.vx[2] = 3.01 * std::sqrt(2000.0);
    EXPECT_EQ(guard.check_motion(survey_motion(fast, all, 1.0, 9.81, comm)), Problem::speed);
    Particles lost = p;
    lost.y[1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(guard.check_motion(survey_motion(lost, all, 1.0, 9.81, comm)), Problem::non_finite);

    // No energy check before the baseline, which the survey after the first step sets.
    MotionSurvey rising = survey_motion(p, all, 1.0, 9.81, comm);
    const double base = rising.energies.total;
    int elastic_calls = 0;
    const auto elastic = [&] {
        ++elastic_calls;
        return 0.5;
    };
    const ForceSurvey calm = survey_forces(p, all, 1000.0, comm);
    EXPECT_FALSE(guard.check_forces(calm, 0, rising.energies, elastic));
    EXPECT_FALSE(guard.check_forces(calm, 1, rising.energies, elastic));
    EXPECT_FALSE(guard.check_forces(calm, 2, rising.energies, elastic));
    EXPECT_EQ(elastic_calls, 1);
    EXPECT_TRUE(guard.baseline().set);
    EXPECT_EQ(guard.baseline().total, base);
    // Allowed: the baseline, its elastic energy and 2 % of the energy scale (10 J/m).
    rising.energies.total = base + 0.5 + 0.19;
    EXPECT_FALSE(guard.check_motion(rising));
    rising.energies.total = base + 0.5 + 0.21;
    EXPECT_EQ(guard.check_motion(rising), Problem::energy);
    // blow-up-energy moves that 2 %, and inf switches the check off.
    for (const double fraction : {0.05, std::numeric_limits<double>::infinity()}) {
        Scene tolerant;
        tolerant.stepping.blow_up_energy = fraction;
        StabilityGuard other(tolerant, 10.0);
        other.restore(guard.baseline());
        rising.energies.total = base + 0.5 + 0.49;
        EXPECT_FALSE(other.check_motion(rising)) << fraction;
        rising.energies.total = base + 0.5 + 0.51;
        EXPECT_EQ(other.check_motion(rising), std::isinf(fraction) ? std::nullopt : std::optional(Problem::energy))
            << fraction;
    }

    Particles packed = p;
    packed.rho[0] = 50.01 * 1000.0;
    EXPECT_EQ(guard.check_forces(survey_forces(packed, all, 1000.0, comm), 5, rising.energies, elastic),
              Problem::density);
    Particles broken = p;
    broken.ax[2] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(guard.check_forces(survey_forces(broken, all, 1000.0, comm), 5, rising.energies, elastic),
              Problem::non_finite);
}

TEST(StabilityGuard, TheDiagnosisNamesTheFastestParticle) {
    // A speed threshold no fall can keep under: the first step fails. The particle it names is
    // the fastest of that step, found here by a twin run without the threshold.
    const auto scene = [](const char* threshold) {
        return load_run_config({"--case", "dam-break", "--g", "50", "--blow-up-speed", threshold}).scene;
    };
    SerialComm comm;
    Simulation twin(scene("inf"), comm);
    twin.step();
    std::int64_t fastest = -1;
    double top = 0.0;
    const Particles& p = twin.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (std::hypot(p.vx[i], p.vy[i]) > top) {
            top = std::hypot(p.vx[i], p.vy[i]);
            fastest = p.id[i];
        }
    }
    Simulation failing(scene("1e-5"), comm);
    try {
        failing.step();
        FAIL() << "the step should have stopped the run";
    } catch (const Unstable& stop) {
        const std::string message = stop.what();
        EXPECT_NE(message.find("unstable at step 1 (t = 0.0001 s): particle " + std::to_string(fastest) + " moves at"),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("stopped with the last good state, step 0 (t = 0 s)"), std::string::npos) << message;
    }
    EXPECT_TRUE(failing.went_unstable());
    EXPECT_EQ(failing.steps_done(), 0);  // back at the state it started the step from
    EXPECT_EQ(failing.energies().kinetic, 0.0);
}

// The force survey against the particles one by one, in the order of the slots, as its formulas
// say: random states of every size from 0 to 40 and some large ones, slots not owned among them,
// densities within a rounding of whole and half units of 2^-30 and beyond the cap of 64, on 1
// and 3 threads; then infinities and NaN, which must be seen.
TEST(StabilityGuard, TheForceSurveyIsTheOneByOneSurveyOfTheOwnedSlots) {
    SerialComm comm;
    const double rho0 = 1000.0;
    std::mt19937_64 random(17);
    std::uniform_real_distribution<double> acceleration(-50.0, 50.0), deviation(-0.3, 0.3);
    const auto one_by_one = [&](const Particles& p, const std::vector<std::uint8_t>& owned) {
        ForceSurvey expected;
        std::uint64_t units = 0;  // wrapping, as a NaN's units make it
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!owned[i]) continue;
            const double a2 = p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i];
            expected.non_finite = expected.non_finite || !std::isfinite(a2 + p.rho[i]);
            if (a2 > expected.max_acceleration) expected.max_acceleration = a2;
            if (p.rho[i] > expected.max_density) expected.max_density = p.rho[i];
            if (p.rho[i] < expected.min_density) expected.min_density = p.rho[i];
            const double ratio = std::fabs(p.rho[i] - rho0) / rho0;
            // The whole units toward zero, here by floor (the ratio is not negative); a NaN gives
            // the lowest int64, as a conversion of NaN does on x86-64.
            units += std::isnan(ratio) ? std::uint64_t{1} << 63
                                       : static_cast<std::uint64_t>(std::floor(std::min(ratio, 64.0) * 0x1p30));
        }
        expected.max_acceleration = std::sqrt(expected.max_acceleration);
        expected.deviation_units = static_cast<std::int64_t>(units);
        return expected;
    };
    const auto expect_the_same = [&](const Particles& p, const std::vector<std::uint8_t>& owned) {
        const ForceSurvey expected = one_by_one(p, owned);
        for (const unsigned threads : {1u, 3u}) {
            const ForceSurvey seen = survey_forces(p, owned, rho0, comm, {.threads = threads, .minimum_share = 4});
            EXPECT_EQ(seen.non_finite, expected.non_finite) << p.size() << " particles, " << threads << " threads";
            EXPECT_EQ(seen.max_acceleration, expected.max_acceleration) << p.size() << " particles";
            EXPECT_EQ(seen.max_density, expected.max_density) << p.size() << " particles";
            EXPECT_EQ(seen.min_density, expected.min_density) << p.size() << " particles";
            EXPECT_EQ(seen.deviation_units, expected.deviation_units) << p.size() << " particles";
        }
    };
    const auto random_state = [&](std::size_t n) {
        Particles p;
        p.resize(n);
        std::vector<std::uint8_t> owned(n);
        for (std::size_t i = 0; i < n; ++i) {
            p.ax[i] = acceleration(random);
            p.ay[i] = acceleration(random);
            switch (random() % 4) {
                case 0:  // about a whole or a half number of units from rho0
                    p.rho[i] = rho0 + rho0 * std::ldexp(static_cast<double>(random() % 4096) / 2 - 1024, -30);
                    break;
                case 1:  // beyond the cap
                    p.rho[i] = rho0 * (70.0 + deviation(random));
                    break;
                default:
                    p.rho[i] = rho0 * (1.0 + deviation(random));
            }
            owned[i] = random() % 5 != 0;
        }
        return std::pair{p, owned};
    };
    for (const std::size_t n : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 17, 23, 31, 40, 1001, 4096}) {
        auto [p, owned] = random_state(n);
        expect_the_same(p, owned);
        expect_the_same(p, std::vector<std::uint8_t>(n, 1));  // one rank's: no slot of a halo
    }
    constexpr double infinity = std::numeric_limits<double>::infinity();
    for (const std::size_t at : {0, 1, 6, 7}) {
        for (const double bad : {infinity, -infinity, std::numeric_limits<double>::quiet_NaN()}) {
            auto [p, owned] = random_state(8);
            owned[at] = 1;
            p.rho[at] = bad;
            expect_the_same(p, owned);
            auto [q, owned_q] = random_state(8);
            owned_q[at] = 1;
            q.ax[at] = bad;
            expect_the_same(q, owned_q);
        }
    }
}

}  // namespace
}  // namespace sph
