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

// A completed consistent tank run at spacing h and smoothing ratio `ratio`, off by `error`.
ConsistentTankFindings completed_tank(double h, double ratio, double error) {
    ConsistentTankFindings tank{h, ratio};
    tank.averaged_error = error;
    tank.stable = true;
    return tank;
}

TEST(AccuracyReading, QuotesTheConsistentModelsTankEnergyAndFront) {
    AccuracyFindings f = findings(0.58, 0.77);
    for (const auto& [h, error] : {std::pair{0.02, 0.043}, {0.01, 0.032}, {0.005, 0.023}}) {
        f.consistent_tanks.push_back(completed_tank(h, 1.3, error));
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
    EXPECT_NE(text.find("misses ρ0 g (H − y), in parts of ρ0 g H, with 1.3 spacings per smoothing length (the "
                        "default), by 4.3 % at h = 0.02 m, 3.2 % at h = 0.01 m, 2.3 % at h = 0.005 m, falling with "
                        "resolution."),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("falls from 0.44 % at dt = 0.0001 s to 0.028 % at dt = 2.5e-05 s, with pairwise orders 2."),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("Larger steps went unstable"), std::string::npos) << text;
    // A tank error that does not fall is not said to; one that grows all along is.
    f.consistent_tanks[2].averaged_error = 0.05;
    const std::string neither = accuracy_reading(f);
    EXPECT_EQ(neither.find("at h = 0.005 m, falling with resolution"), std::string::npos) << neither;
    EXPECT_EQ(neither.find("at h = 0.005 m, growing with resolution"), std::string::npos) << neither;
    f.consistent_tanks[1].averaged_error = 0.045;
    const std::string growing = accuracy_reading(f);
    EXPECT_NE(growing.find("5 % at h = 0.005 m, growing with resolution."), std::string::npos) << growing;
    // Each smoothing ratio has its own clause, judged on its own runs.
    for (const auto& [h, error] : {std::pair{0.02, 0.015}, {0.01, 0.008}}) {
        f.consistent_tanks.push_back(completed_tank(h, 2.0, error));
    }
    const std::string both = accuracy_reading(f);
    EXPECT_NE(both.find("5 % at h = 0.005 m, growing with resolution; with 2 spacings per smoothing length, by 1.5 % "
                        "at h = 0.02 m, 0.8 % at h = 0.01 m, falling with resolution."),
              std::string::npos)
        << both;
}

// A front that follows Z = 1 + 0.3 T^2 from T = 0, against points of the same front delayed by 0.2:
// the fitted delay is 0.2, after which the difference is the curve's interpolation alone, and the
// RMS without it, the speeds and the first moves are those of the formula.
TEST(FrontComparison, FindsTheDelayOfAMeasuredFrontAndItsSpeed) {
    const auto front = [](double T) { return 1 + 0.3 * T * T; };
    FrontCurve curve;
    curve.h = 0.01;
    for (int k = 0; k <= 400; ++k) {
        curve.T.push_back(k * 0.01);
        curve.Z.push_back(front(k * 0.01));
    }
    Measurements data;
    for (const double T : {0.41, 0.84, 1.19, 1.43, 1.98, 2.51, 3.33}) {
        data.T.push_back(T);
        data.Z.push_back(front(T - 0.2));
    }
    compare_front(curve, data);
    double squares = 0;
    for (const double T : data.T) squares += std::pow(front(T) - front(T - 0.2), 2);
    EXPECT_NEAR(curve.raw_error, std::sqrt(squares / 7), 1e-4);
    EXPECT_NEAR(curve.lag, 0.2, 1e-9);
    EXPECT_LT(curve.lagged_error, 1e-4);
    // Over T = 1.19 ... 3.33, the least-squares slope of 0.3 T^2 is 0.3 cov(T, T^2) / var(T); the
    // delayed points, 0.3 T^2 - 0.12 T + 0.012, have that less 0.12.
    const std::vector<double> late = {1.19, 1.43, 1.98, 2.51, 3.33};
    double mean = 0, mean_square = 0;
    for (const double T : late) mean += T / 5, mean_square += T * T / 5;
    double covariance = 0, variance = 0;
    for (const double T : late) covariance += (T - mean) * (T * T - mean_square), variance += (T - mean) * (T - mean);
    EXPECT_NEAR(curve.speed, 0.3 * covariance / variance, 2e-4);
    EXPECT_NEAR(curve.measured_speed, 0.3 * covariance / variance - 0.12, 1e-9);
    EXPECT_NEAR(curve.start_move, front(0.84) - front(0.41), 1e-4);
    EXPECT_NEAR(curve.measured_start_move, front(0.64) - front(0.21), 1e-12);
}

// The front curves' reading quotes each run's figures, and says the start explains the difference
// only when the delay removes most of it.
TEST(AccuracyReading, QuotesTheConsistentModelsFrontAgainstTime) {
    AccuracyFindings f = findings(0.58, 0.77);
    FrontCurve coarse, fine;
    coarse.h = 0.02, fine.h = 0.0025;
    coarse.raw_error = 0.031, fine.raw_error = 0.27;
    coarse.lag = 0.007, fine.lag = 0.22;
    coarse.lagged_error = 0.03, fine.lagged_error = 0.049;
    coarse.speed = 1.28, fine.speed = 1.32;
    coarse.measured_speed = fine.measured_speed = 1.29;
    coarse.start_move = 0.17, fine.start_move = 0.29;
    coarse.measured_start_move = fine.measured_start_move = 0.11;
    coarse.start_times = fine.start_times = {0.41, 0.84};
    f.fronts = {coarse, fine};
    const std::string text = accuracy_reading(f);
    for (const char* part :
         {"The RMS error of x_front / a is 0.031 and 0.27 at h = 0.02 and 0.0025 m: growing with resolution.",
          "hardly moves between T = 0.41 and 0.84 (by 0.11), while the runs' fronts move by 0.17 and 0.29",
          "they move at dZ/dT = 1.28 and 1.32 against the measurements' 1.29.",
          "0.007 and 0.22 in T, the runs are 0.03 and 0.049 from them.",
          "mostly in its first moments", "without a delay it does not meet the measured front to 0.05."}) {
        EXPECT_NE(text.find(part), std::string::npos) << part << "\n" << text;
    }
    f.fronts[1].lagged_error = 0.2;
    const std::string unexplained = accuracy_reading(f);
    EXPECT_EQ(unexplained.find("first moments"), std::string::npos) << unexplained;
}

}  // namespace
}  // namespace sph::study
