// The exact sum against cases whose true sums are known, and its independence from order and split.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sph/data/exact_sum.hpp"

namespace sph {
namespace {

// Every case adds its terms to an ExactSum one by one and through ExactSumBins, counted and in
// batches: the three must give the same bits.
double exact_sum_of(const std::vector<double>& values) {
    ExactSum sum;
    ExactSumBins bins, batched;
    for (std::size_t k = 0; k < values.size(); ++k) {
        sum.add(values[k]);
        bins.add(values[k]);
        batched.add_to_batch(values[k]);
        if ((k + 1) % ExactSumBins::batch_size == 0) batched.end_batch();
    }
    const double one_by_one = sum.value(), binned = bins.sum().value(), in_batches = batched.sum().value();
    EXPECT_EQ(std::bit_cast<std::uint64_t>(binned), std::bit_cast<std::uint64_t>(one_by_one));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(in_batches), std::bit_cast<std::uint64_t>(one_by_one));
    return one_by_one;
}

TEST(ExactSum, CancellationThatNaiveSummationLoses) {
    EXPECT_EQ(exact_sum_of({1e100, 1.0, -1e100}), 1.0);
    EXPECT_EQ(exact_sum_of({1.0, 1e-300, -1.0}), 1e-300);
    EXPECT_EQ(exact_sum_of({-3.5, 1.25}), -2.25);
    EXPECT_EQ(exact_sum_of({}), 0.0);
    EXPECT_EQ(exact_sum_of({0.0, -0.0}), 0.0);
}

TEST(ExactSum, RoundsTheExactResultOnceToNearest) {
    // 1 + 2^-53 + 2^-60 lies above the midpoint between 1 and 1 + 2^-52: it must round up.
    // Summed left to right in doubles it gives 1 (the first addition ties to even).
    EXPECT_EQ(exact_sum_of({1.0, 0x1p-53, 0x1p-60}), 1.0 + 0x1p-52);
    EXPECT_EQ(exact_sum_of({1.0, 0x1p-53}), 1.0);  // an exact tie rounds to even
    EXPECT_EQ(exact_sum_of({1.0 + 0x1p-52, 0x1p-53}), 1.0 + 0x1p-51);
}

TEST(ExactSum, SubnormalsAndExtremes) {
    const double tiny = std::numeric_limits<double>::denorm_min();
    EXPECT_EQ(exact_sum_of({tiny, tiny, tiny}), 3 * tiny);
    const double big = std::numeric_limits<double>::max();
    EXPECT_EQ(exact_sum_of({big, -big, big}), big);
    EXPECT_TRUE(std::isnan(exact_sum_of({1.0, std::numeric_limits<double>::infinity()})));
    EXPECT_TRUE(std::isnan(exact_sum_of({std::numeric_limits<double>::quiet_NaN()})));
}

TEST(ExactSum, IntegerValuedTermsSumExactly) {
    // Terms that are integer multiples of 2^-20 below 2^20: their exact sum is computable in int64.
    std::mt19937_64 random(7);
    std::vector<double> values;
    std::int64_t truth = 0;
    for (int i = 0; i < 100000; ++i) {
        const std::int64_t units = static_cast<std::int64_t>(random() % (1u << 30)) - (1 << 29);
        truth += units;
        values.push_back(std::ldexp(static_cast<double>(units), -20));
    }
    EXPECT_EQ(exact_sum_of(values), std::ldexp(static_cast<double>(truth), -20));
}

TEST(ExactSum, SameBitsInAnyOrderAndAnySplit) {
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-60, 60);
    std::vector<double> values;
    for (int i = 0; i < 20000; ++i) values.push_back(std::ldexp(mantissa(random), exponent(random)));
    const double reference = exact_sum_of(values);
    for (int trial = 0; trial < 5; ++trial) {
        std::shuffle(values.begin(), values.end(), random);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(exact_sum_of(values)), std::bit_cast<std::uint64_t>(reference));
        // Split into "ranks" and merged, as a reduction does.
        ExactSum parts[3];
        for (std::size_t i = 0; i < values.size(); ++i) parts[(i * 7 + trial) % 3].add(values[i]);
        parts[0].merge(parts[1]);
        parts[0].merge(ExactSum::from_raw(parts[2].limbs(), parts[2].saw_non_finite()));
        EXPECT_EQ(std::bit_cast<std::uint64_t>(parts[0].value()), std::bit_cast<std::uint64_t>(reference));
    }
    // Against an independent, more precise (but not exact) sum.
    long double wide = 0;
    for (const double v : values) wide += v;
    EXPECT_NEAR(reference, static_cast<double>(wide), 1e-12 * std::abs(reference));
}

// The bins hold 1024 of the largest mantissas of one exponent before they empty into the sum.
TEST(ExactSum, BinsFullOfTheLargestMantissasOfOneExponent) {
    const double largest = std::nextafter(2.0, 0.0);  // (2^53 - 1) * 2^-52
    for (const double sign : {1.0, -1.0}) {
        for (const std::size_t count : {1023u, 1024u, 1025u, 5000u}) {
            const std::vector<double> values(count, sign * largest);
            // count * (2^53 - 1) * 2^-52 is exact in a long double's 64-bit mantissa.
            const long double truth = static_cast<long double>(count) * sign * largest;
            EXPECT_EQ(exact_sum_of(values), static_cast<double>(truth)) << count;
        }
    }
    // Subnormals (the bin of exponent 0, no implicit bit) beside normal numbers.
    const double subnormal = std::numeric_limits<double>::denorm_min() * 3;
    EXPECT_EQ(exact_sum_of({subnormal, 1.0, subnormal, -1.0}), 2 * subnormal);
}

// The bins take the terms of one sign as they come, over exponents that widen both ways within a
// batch; zeros, and terms of the other sign, go past them to the sum. The terms are integer
// multiples of 2^-40, so their sum is known exactly as an integer (here below 2^63).
TEST(ExactSum, TermsOfOneSignAmongZerosAndTheOtherSignSumToTheirIntegerTotal) {
    std::mt19937_64 random(13);
    for (const int sign : {1, -1}) {
        for (const int other_sign_every : {0, 7, 1000}) {
            std::vector<double> values;
            std::int64_t truth = 0;
            for (int i = 0; i < 20000; ++i) {
                // From 1 unit to below 2^39: exponents a run of bins 39 wide.
                std::int64_t units = static_cast<std::int64_t>(random() >> (random() % 63 + 1)) >> 24;
                if (i % 11 == 0) units = 0;
                if (other_sign_every != 0 && i % other_sign_every == 3) units = -units;
                truth += sign * units;
                values.push_back(std::ldexp(static_cast<double>(sign * units), -40));
            }
            // Converting the integer to a double rounds once, to nearest, as the exact sum must.
            EXPECT_EQ(exact_sum_of(values), std::ldexp(static_cast<double>(truth), -40))
                << "sign " << sign << ", other sign every " << other_sign_every;
        }
    }
}

}  // namespace
}  // namespace sph
