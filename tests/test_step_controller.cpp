// The step controller against what its steps must be: dt in fixed mode, landing exactly on every
// output time in adaptive mode without slivers, the fixed steps to the bit where no limit binds,
// and a collapse that changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "sph/model/time_step.hpp"
#include "sph/run/step_controller.hpp"
#include "sph/study/study.hpp"

namespace sph {
namespace {

Scene scene_with(DtMode mode, double dt, double T) {
    Scene scene;
    scene.stepping.mode = mode;
    scene.params.dt = dt;
    scene.params.T = T;
    return scene;
}

// Limits whose stable step (coefficients applied) is `stable` [s], set by the force limit.
StepLimits limits_allowing(double stable) {
    StepLimits limits;
    limits.force = stable / stability_coefficients.of(2);
    return limits;
}

TEST(StepController, FixedModeTakesDtAndCountsEveryStepAsAnOutput) {
    StepController controller(scene_with(DtMode::fixed, 1e-4, 1e-3));
    long steps = 0;
    while (!controller.finished()) {
        const auto dt = controller.choose(limits_allowing(1.0));
        ASSERT_TRUE(dt);
        EXPECT_EQ(*dt, 1e-4);
        EXPECT_EQ(controller.kick(*dt), steps == 0 ? 0.5e-4 : 1e-4);
        controller.advance(*dt);
        ++steps;
        EXPECT_EQ(controller.clock().outputs, steps);
        EXPECT_EQ(controller.clock().time, static_cast<double>(steps) * 1e-4);
        EXPECT_TRUE(controller.clock().at_output);
    }
    EXPECT_EQ(steps, 10);
    EXPECT_EQ(controller.state().first_excess.step, -1);
}

TEST(StepController, FixedModeRecordsTheFirstStepThatExceedsABound) {
    StepController controller(scene_with(DtMode::fixed, 1e-4, 1e-3));
    for (int n = 0; n < 3; ++n) controller.advance(*controller.choose(limits_allowing(1.0)));
    controller.advance(*controller.choose(limits_allowing(0.5e-4)));
    controller.advance(*controller.choose(limits_allowing(0.1e-4)));
    const LimitExcess& excess = controller.state().first_excess;
    EXPECT_EQ(excess.step, 4);
    EXPECT_EQ(excess.time, 3 * 1e-4);
    EXPECT_EQ(excess.bound, 0.5e-4);
    EXPECT_EQ(excess.limit, 2);  // the force limit
}

TEST(StepController, AdaptiveStepsLandOnEveryOutputTimeWithoutSlivers) {
    // A stable step of 0.3 output intervals: 0.3, 0.3, then the remaining 0.4 split in two, at
    // every interval (a step above half the rest is halved rather than leave a sliver).
    const double interval = 1e-3;
    StepController controller(scene_with(DtMode::adaptive, interval, 5 * interval));
    std::vector<double> steps;
    while (!controller.finished()) {
        const auto dt = controller.choose(limits_allowing(0.3 * interval));
        ASSERT_TRUE(dt);
        EXPECT_LE(*dt, 0.3 * interval);
        steps.push_back(*dt);
        controller.advance(*dt);
        const StepClock& clock = controller.clock();
        if (clock.at_output) {
            EXPECT_EQ(clock.time, static_cast<double>(clock.outputs) * interval) << "output times are exact";
        } else {
            EXPECT_LT(clock.time, static_cast<double>(clock.outputs + 1) * interval);
        }
    }
    EXPECT_EQ(controller.clock().outputs, 5);
    ASSERT_EQ(steps.size(), 20u);
    for (std::size_t k = 0; k < steps.size(); k += 4) {
        EXPECT_NEAR(steps[k] / interval, 0.3, 1e-12);
        EXPECT_NEAR(steps[k + 1] / interval, 0.3, 1e-12);
        EXPECT_NEAR(steps[k + 2] / interval, 0.2, 1e-12);
        EXPECT_NEAR(steps[k + 3] / interval, 0.2, 1e-12);
    }
    EXPECT_EQ(controller.state().record.binding_steps(2), 10);  // the two 0.3 steps of each interval
}

TEST(StepController, AdaptiveStepsAreTheFixedOnesWhereNoLimitBinds) {
    StepController fixed(scene_with(DtMode::fixed, 1e-4, 0.01));
    StepController adaptive(scene_with(DtMode::adaptive, 1e-4, 0.01));
    while (!fixed.finished()) {
        const double a = *fixed.choose(limits_allowing(1.0)), b = *adaptive.choose(limits_allowing(1.0));
        ASSERT_EQ(a, b);
        ASSERT_EQ(fixed.kick(a), adaptive.kick(b));
        fixed.advance(a);
        adaptive.advance(b);
        ASSERT_EQ(fixed.clock().time, adaptive.clock().time);
    }
    EXPECT_TRUE(adaptive.finished());
}

TEST(StepController, DtMaxCapsTheAdaptiveStep) {
    Scene scene = scene_with(DtMode::adaptive, 1e-3, 1e-2);
    scene.stepping.dt_max = 2.5e-4;
    StepController controller(scene);
    EXPECT_EQ(*controller.choose(limits_allowing(1.0)), 2.5e-4);
}

TEST(StepController, ACollapsedStepIsRefusedAndChangesNothing) {
    StepController controller(scene_with(DtMode::adaptive, 1e-3, 1e-2));
    controller.advance(*controller.choose(limits_allowing(0.4e-3)));
    const StepController::State before = controller.state();
    EXPECT_FALSE(controller.choose(limits_allowing(0.999e-9)));
    EXPECT_EQ(controller.state().record.steps(), before.record.steps());
    EXPECT_EQ(controller.clock().time, before.clock.time);
    EXPECT_EQ(controller.clock().at_output, before.clock.at_output);
    EXPECT_TRUE(controller.choose(limits_allowing(1.001e-9)));  // a millionth of dt is still a step
}

TEST(StepController, UnequalStepsKickByHalfTheirSum) {
    StepController controller(scene_with(DtMode::adaptive, 1e-3, 1e-2));
    const double first = *controller.choose(limits_allowing(0.4e-3));
    EXPECT_EQ(controller.kick(first), 0.5 * first);
    controller.advance(first);
    const double second = *controller.choose(limits_allowing(0.25e-3));
    EXPECT_EQ(controller.kick(second), 0.5 * (first + second));
}

// The README quotes the coefficients the code uses: a change of them that forgets the README
// fails here.
TEST(Readme, QuotesTheStabilityCoefficientsTheCodeUses) {
    std::ifstream in(std::string(SPH_SOURCE_DIR) + "/README.md");
    ASSERT_TRUE(in) << "README.md not found in " << SPH_SOURCE_DIR;
    std::string text, word;
    while (in >> word) text += word + " ";  // its lines run on
    const auto& coursework = stability_coefficients.values;
    const auto& consistent = consistent_stability_coefficients.values;
    // As the README writes them: 0.5, 0.15, and 1.0 rather than 1.
    const auto shown = [](double value) {
        const std::string digits = study::number(value);
        return digits.find('.') == std::string::npos ? digits + ".0" : digits;
    };
    const std::string coursework_words = "acoustic " + shown(coursework[0]) + ", viscous " +
                                         shown(coursework[1]) + " and the customary force " +
                                         shown(coursework[2]) + ".";
    const std::string consistent_words = "a Courant number of " + shown(consistent[0]) +
                                         " on its smoothing length l, with c0 + |v|max, and " +
                                         shown(consistent[1]) + " on ρ0 l² / μ.";
    EXPECT_NE(text.find(coursework_words), std::string::npos) << coursework_words;
    EXPECT_NE(text.find(consistent_words), std::string::npos) << consistent_words;
}

}  // namespace
}  // namespace sph
