// Kernel values at chosen q against model.md's formulas, and the pair terms against the textbook
// form of steps 3 and 4.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>

#include "sph/model/consistent_model.hpp"
#include "sph/model/kernels.hpp"
#include "sph/model/lanes.hpp"

namespace sph {
namespace {

constexpr double h = 0.01;
constexpr double pi = std::numbers::pi;

TEST(Kernels, DensityKernelAtChosenQ) {
    const Kernels k(h);
    EXPECT_DOUBLE_EQ(k.density(0.0), 4.0 / (pi * h * h));
    const double r = 0.5 * h;
    EXPECT_DOUBLE_EQ(k.density(r * r), 4.0 / (pi * h * h) * 0.75 * 0.75 * 0.75);
    EXPECT_EQ(k.density(h * h), 0.0);  // q = 1 is outside the support
    EXPECT_EQ(k.density(4 * h * h), 0.0);
    EXPECT_DOUBLE_EQ(k.density_shape(r * r) * k.density_coefficient, k.density(r * r));
    EXPECT_EQ(k.density_shape(1.5 * h * h), 0.0);
}

TEST(Kernels, DensityKernelIntegratesToOne) {
    // The 2-D kernel is normalised: the integral of phi_d over the disc of radius h is 1.
    const Kernels k(h);
    double integral = 0.0;
    const int n = 20000;
    for (int s = 0; s < n; ++s) {
        const double r = (s + 0.5) * h / n;
        integral += k.density(r * r) * 2 * pi * r * (h / n);
    }
    EXPECT_NEAR(integral, 1.0, 1e-8);
}

TEST(Kernels, PressureGradientAtChosenQ) {
    const Kernels k(h);
    EXPECT_DOUBLE_EQ(k.pressure_gradient_factor(0.5 * h), -30.0 / (pi * h * h * h) * 0.25 / 0.5);
    EXPECT_DOUBLE_EQ(k.pressure_gradient_factor(0.25 * h), -30.0 / (pi * h * h * h) * 0.75 * 0.75 / 0.25);
    EXPECT_EQ(k.pressure_gradient_factor(h), 0.0);
    EXPECT_EQ(k.pressure_gradient_factor(0.0), 0.0);  // coincident: no direction, no force
}

TEST(Kernels, ViscousLaplacianAtChosenQ) {
    const Kernels k(h);
    EXPECT_DOUBLE_EQ(k.viscous_laplacian(0.0), 40.0 / (pi * h * h * h * h));
    EXPECT_DOUBLE_EQ(k.viscous_laplacian(0.5 * h), 20.0 / (pi * h * h * h * h));
    EXPECT_EQ(k.viscous_laplacian(h), 0.0);
}

TEST(Kernels, PairTermsEqualTheFormulasOfSteps3And4) {
    const Kernels k(h);
    const double volume = 7.8e-8, p_i = 150.0, p_j = -40.0, mu = 1.3;
    for (const double q : {0.05, 0.3, 0.5, 0.99}) {
        const double textbook_pressure = -volume * (p_i + p_j) / 2 * k.pressure_gradient_factor(q * h);
        // 1 - q loses digits near q = 1, and the textbook form recomputes q from q h.
        EXPECT_NEAR(pressure_scale(k) * pressure_pair(true, q, volume, p_i, p_j), textbook_pressure,
                    1e-12 * std::abs(textbook_pressure))
            << "q = " << q;
        const double textbook_viscous = -mu * volume * k.viscous_laplacian(q * h);
        EXPECT_NEAR(viscous_scale(k, mu) * viscous_pair(true, q, volume), textbook_viscous,
                    1e-12 * std::abs(textbook_viscous))
            << "q = " << q;
    }
    EXPECT_EQ(pressure_pair(false, 0.5, volume, p_i, p_j), 0.0);
    EXPECT_EQ(viscous_pair(false, 0.5, volume), 0.0);
}

TEST(Kernels, CoincidentPairsAddZeroNotNaN) {
    // q = 0 makes (1 - q)^2 / q infinite; the mask must turn it into an exact zero.
    const double value = pressure_pair(false, 0.0, 1e-7, 10.0, 10.0);
    EXPECT_EQ(value, 0.0);
    EXPECT_FALSE(std::signbit(value));
    EXPECT_EQ(keep_if(false, std::numeric_limits<double>::quiet_NaN()), 0.0);
    EXPECT_EQ(keep_if(false, -std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_EQ(keep_if(true, -2.5), -2.5);
}

// The density loop takes two candidates at a time (lanes.hpp): each lane must give the bits of
// the kernel on one double, in the support, at its edge, beyond it and at r = 0.
template <typename Kernel>
void expect_lanes_give_the_scalar_bits(const Kernel& kernel) {
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> fraction(0.0, 1.3);
    std::vector<double> r2 = {0.0, kernel.h2, std::nextafter(kernel.h2, 0.0), 4.0 * kernel.h2};
    for (int k = 0; k < 1000; ++k) r2.push_back(fraction(random) * kernel.h2);
    for (std::size_t k = 0; k + 1 < r2.size(); ++k) {
        const Lanes shapes = kernel.density_shape(load_lanes(&r2[k]));
        for (std::uint32_t lane = 0; lane < lane_count; ++lane) {
            const double scalar = kernel.density_shape(r2[k + lane]);
            EXPECT_EQ(std::bit_cast<std::uint64_t>(shapes[lane]), std::bit_cast<std::uint64_t>(scalar))
                << "r^2 / h^2 = " << r2[k + lane] / kernel.h2;
        }
    }
}

TEST(Kernels, TheDensityShapeOfTwoLanesIsThatOfEachDoubleBitForBit) {
    expect_lanes_give_the_scalar_bits(Kernels(h));
    expect_lanes_give_the_scalar_bits(WendlandKernel(2.0 * h));
}

TEST(Kernels, LanesMaskANaNToPositiveZeroAsOneDoubleDoes) {
    const Lanes values{std::numeric_limits<double>::quiet_NaN(), -2.5};
    const LaneMask keep = Lanes{1.0, 1.0} < Lanes{0.0, 2.0};  // false, true
    const Lanes kept = keep_if(keep, values);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(kept[0]), std::uint64_t{0});
    EXPECT_EQ(kept[1], -2.5);
}

TEST(Kernels, EquationOfState) {
    EXPECT_DOUBLE_EQ(pressure_of(1010.0, 2000.0, 1000.0), 20000.0);
    EXPECT_DOUBLE_EQ(pressure_of(990.0, 2000.0, 1000.0), -20000.0);
}

}  // namespace
}  // namespace sph
