// A short version of `sph-study accuracy`: the observed orders of the two schemes in time, on the
// four-particle scene through its first collisions, against a run with dt / 64; and the free fall
// of one particle, exact to round-off under the leap-frog with its half first kick.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sph/study/study.hpp"

namespace {

using namespace sph;

double order_of(const char* scheme) {
    const std::vector<double> steps = {4e-4, 2e-4, 1e-4, 5e-5};
    const std::vector<std::string> common = {"--T", "0.4", "--scheme", scheme};
    auto with = [&](std::vector<std::string> more) {
        more.insert(more.begin(), common.begin(), common.end());
        return more;
    };
    const auto reference = study::run_scene(study::load_scene("four-particles", with({"--dt", "7.8125e-7"})));
    EXPECT_TRUE(reference.stable) << reference.failure;
    std::vector<double> errors;
    for (const double dt : steps) {
        const auto run =
            study::run_scene(study::load_scene("four-particles", with({"--dt", study::number(dt, 17)})));
        EXPECT_TRUE(run.stable) << run.failure;
        errors.push_back(study::rms_distance(run.final_state, reference.final_state));
    }
    return study::observed_order(steps, errors);
}

TEST(Accuracy, TheCourseworkSchemeIsFirstOrderThroughCollisions) {
    const double order = order_of("coursework");
    // Viscosity from half-step velocities and walls that clamp at step granularity: first order.
    EXPECT_GT(order, 0.8);
    EXPECT_LT(order, 1.5);
}

TEST(Accuracy, TheSecondOrderSchemeIsSecondOrderThroughCollisions) {
    const double order = order_of("second-order");
    EXPECT_GT(order, 1.8);
    EXPECT_LT(order, 2.5);
}

TEST(Accuracy, OneBounceIsExactInTheSecondOrderScheme) {
    // The bounce at the crossing follows the same constant-acceleration motion as leap-frog does
    // in flight, so one particle stays exact through its bounce: the errors against a run with a
    // 64 times smaller step are round-off at every step size.
    const auto run = [](const std::string& dt) {
        return study::run_scene(study::load_scene("one-particle", {"--T", "0.6", "--scheme", "second-order", "--dt", dt}));
    };
    const auto reference = run("1.5625e-6");
    for (const char* dt : {"4e-4", "1e-4"}) {
        EXPECT_LT(study::rms_distance(run(dt).final_state, reference.final_state), 1e-10) << dt;
    }
    // The coursework scheme puts the particle on the line instead: an error of the order of the
    // distance it would have travelled past it.
    const auto coursework = study::run_scene(study::load_scene("one-particle", {"--T", "0.6", "--dt", "4e-4"}));
    EXPECT_GT(study::rms_distance(coursework.final_state, reference.final_state), 1e-6);
}

TEST(Accuracy, AdaptiveStepsAreTheFixedOnesWhereNoLimitBinds) {
    // The dam break's stable step (about 5e-4 s) is above dt = 1e-4: adaptive mode then takes the
    // fixed steps, to the bit. Where the bound binds (dt = 1e-3) it takes more, shorter steps.
    const auto fixed = study::run_scene(study::load_scene("dam-break", {"--T", "0.2"}));
    const auto adaptive = study::run_scene(study::load_scene("dam-break", {"--T", "0.2", "--dt-mode", "adaptive"}));
    EXPECT_EQ(adaptive.steps, fixed.steps);
    EXPECT_TRUE(adaptive.final_state.x == fixed.final_state.x && adaptive.final_state.y == fixed.final_state.y);
    const auto bound = study::run_scene(study::load_scene("dam-break", {"--T", "0.2", "--dt", "1e-3", "--dt-mode", "adaptive"}));
    EXPECT_GT(bound.steps, 200);
    EXPECT_LE(bound.record.largest_number(0), stability_coefficients.of(0) * (1 + 1e-12));
}

TEST(Accuracy, FreeFallIsExactToRoundOffUntilTheBounce) {
    // Round-off only: a unit in the last place of y per step, at most (3000 steps of 1e-4 s).
    for (const char* scheme : {"coursework", "second-order"}) {
        EXPECT_LT(study::free_fall_deviation(scheme), 3000 * 0x1p-52 * 0.5) << scheme;
    }
}

}  // namespace
