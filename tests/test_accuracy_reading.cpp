// docs/accuracy.md's reading is written from the study's measurements: what it says follows the
// figures it is given, and it quotes them.
#include <gtest/gtest.h>

#include <string>

#include "sph/study/accuracy_findings.hpp"

namespace sph::study {
namespace {

Point surge(const std::string& scheme, const std::string& mode, double h, double error) {
    Point p{"resolution: surge front", "column, mu = 1", scheme, mode, h, {}, error};
    p.result.stable = true;
    p.result.steps = mode == "fixed" ? 5000 : 1000;
    return p;
}

AccuracyFindings findings(double coarse_error, double fine_error) {
    AccuracyFindings f;
    f.orders = {{"four-particles", "coursework", 1.02, {0.97, 1.08}, 3}, {"four-particles", "second-order", 2.01, {1.5, 3.3}, 3}};
    f.free_fall = {1.5e-14, 1.6e-14};
    f.points = {surge("coursework", "fixed", 0.02, coarse_error), surge("coursework", "fixed", 0.0025, fine_error),
                surge("coursework", "adaptive", 0.0025, fine_error)};
    TankFindings still{{0.02, 0.01}};
    still.gradient = {116, 151, 129};
    still.error = {44, 50, 56};
    still.potential_swing = 0.019;
    still.stable = true;
    TankFindings coarse{{0.02, 0.02}};
    coarse.gradient = {61.5, 132, 179};
    coarse.error = {89.4, 100, 126};
    coarse.stable = true;
    f.tanks = {coarse, still};
    return f;
}

TEST(AccuracyReading, SaysWhatTheFiguresShowAndQuotesThem) {
    const std::string growing = accuracy_reading(findings(0.58, 0.77));
    EXPECT_NE(growing.find("The coursework scheme is first order (least-squares slope 1.02, pairwise orders 0.97 to 1.1)"),
              std::string::npos) << growing;
    // The second-order scheme's spread, not a rounded 2.0 alone.
    EXPECT_NE(growing.find("ranges from 1.5 to 3.3"), std::string::npos) << growing;
    EXPECT_NE(growing.find("grows with resolution (coursework scheme, fixed steps: 0.58 at h = 0.02 m, 0.77 at h = 0.0025 m)"),
              std::string::npos) << growing;
    EXPECT_NE(growing.find("5 times fewer steps"), std::string::npos) << growing;
    // The tank that does not settle is quoted at each time, and a coarse one's gradient with three digits.
    EXPECT_NE(growing.find("116, 151 and 129, E_p swinging by ±1.9 %"), std::string::npos) << growing;
    EXPECT_NE(growing.find("gradient after 1 s is 61.5 times"), std::string::npos) << growing;

    const std::string falling = accuracy_reading(findings(0.58, 0.05));
    EXPECT_NE(falling.find("falls with resolution"), std::string::npos) << falling;
    EXPECT_EQ(falling.find("grows with resolution"), std::string::npos) << falling;
}

TEST(AccuracyReading, QuotesTheConsistentModelsTankEnergyAndFront) {
    AccuracyFindings f = findings(0.58, 0.77);
    for (const auto& [h, error] : {std::pair{0.02, 0.043}, {0.01, 0.032}, {0.005, 0.023}}) {
        ConsistentTankFindings tank{h};
        tank.averaged_error = error;
        tank.stable = true;
        f.consistent_tanks.push_back(tank);
    }
    // An unstable largest step, then errors that fall four times per halving: order 2.
    f.consistent_energy = {{2e-4, NAN, 13.0}, {1e-4, 0.0572, 13.0}, {5e-5, 0.0143, 13.0}, {2.5e-5, 0.003575, 13.0}};
    Point coarse{consistent_surge_study, "column, consistent model, mu = 0.001", "second-order", "fixed", 0.02, {}, 0.13};
    Point fine = coarse;
    fine.resolution = 0.0025;
    fine.error = 0.29;
    f.points.push_back(coarse);
    f.points.push_back(fine);
    // The column's height in the same runs.
    for (auto [point, error] : {std::pair{coarse, 0.21}, {fine, 0.04}}) {
        point.study = column_height_study_of(consistent_surge_study);
        point.error = error;
        f.points.push_back(point);
    }
    Point coursework_height{column_height_study_of(surge_study), "column, mu = 1", "coursework", "fixed", 0.01, {}, 0.33};
    f.points.push_back(coursework_height);
    const std::string text = accuracy_reading(f);
    EXPECT_NE(text.find("The RMS error of H / 2a over their points is 0.33 with the coursework's μ = 1 Pa s; the "
                        "consistent model has 0.21 at h = 0.02 m and 0.04 at h = 0.0025 m, falling with resolution."),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("misses ρ0 g (H − y) by 4.3 % at h = 0.02 m, 3.2 % at h = 0.01 m, 2.3 % at h = 0.005 m of ρ0 g H, "
                        "falling with resolution"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("falls from 0.44 % at dt = 0.0001 s to 0.028 % at dt = 2.5e-05 s, with pairwise orders 2."),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("Larger steps went unstable"), std::string::npos) << text;
    EXPECT_NE(text.find("has 0.13 at h = 0.02 m and 0.29 at h = 0.0025 m."), std::string::npos) << text;
    // A tank error that does not fall is not said to; one that grows all along is.
    f.consistent_tanks[2].averaged_error = 0.05;
    const std::string neither = accuracy_reading(f);
    EXPECT_EQ(neither.find("of ρ0 g H, falling with resolution"), std::string::npos) << neither;
    EXPECT_EQ(neither.find("of ρ0 g H, growing with resolution"), std::string::npos) << neither;
    f.consistent_tanks[1].averaged_error = 0.045;
    const std::string growing = accuracy_reading(f);
    EXPECT_NE(growing.find("5 % at h = 0.005 m of ρ0 g H, growing with resolution."), std::string::npos) << growing;
}

}  // namespace
}  // namespace sph::study
