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

}  // namespace
}  // namespace sph::study
