// Numbers in the files: the shortest text that reads back as the same double, so that a file is
// exact and as short as exactness allows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

#include "sph/io/number_format.hpp"
#include "sph/io/positions_file.hpp"

namespace sph {
namespace {

TEST(NumberFormat, ADoubleIsWrittenShortestAndReadsBackExactly) {
    EXPECT_EQ(shortest_number(2 * 1e-4), "0.0002");  // %.17g writes 0.00020000000000000001
    EXPECT_EQ(shortest_number(0.1 + 0.2), "0.30000000000000004");
    EXPECT_EQ(shortest_number(1000), "1000");
    EXPECT_EQ(shortest_number(-0.0), "-0");
    std::string line;
    append_number(line, 1.5);
    line += ' ';
    append_number(line, -2.25e-300);
    EXPECT_EQ(line, "1.5 -2.25e-300");

    // Against printf: every double of a wide spread reads back the same, and with one significant
    // digit fewer it would not: the text is the shortest that is exact.
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-300, 300);
    for (int k = 0; k < 100000; ++k) {
        const double value = std::ldexp(mantissa(random), exponent(random)) * (k % 2 ? 1.0 : 1e-290);
        const std::string text = shortest_number(value);
        EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
        std::string digits;
        for (const char c : text.substr(0, text.find('e'))) {
            if (c >= '0' && c <= '9' && !(digits.empty() && c == '0')) digits += c;
        }
        while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
        ASSERT_LE(digits.size(), 17u) << text;
        if (digits.size() > 1) {
            char fewer[400];
            std::snprintf(fewer, sizeof fewer, "%.*g", static_cast<int>(digits.size()) - 1, value);
            EXPECT_NE(std::strtod(fewer, nullptr), value) << text << " could be " << fewer;
        }
    }
}

TEST(NumberFormat, TheFinalPositionsAreOneLinePerParticleInIdOrderOnAnyNumberOfThreads) {
    // Ids shuffled, with gaps where particles left: every line holds its particle's exact x and y,
    // lines in id order; the pieces that threads write follow each other into the same text.
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Particles particles;
    particles.resize(5003);
    std::vector<std::int64_t> ids(particles.size());
    std::iota(ids.begin(), ids.end(), std::int64_t{0});
    for (std::int64_t& id : ids) id = 3 * id + 1;
    std::shuffle(ids.begin(), ids.end(), random);
    for (std::size_t k = 0; k < particles.size(); ++k) {
        particles.id[k] = ids[k];
        particles.x[k] = u(random);
        particles.y[k] = std::ldexp(u(random), static_cast<int>(k % 40) - 20);
    }
    const auto joined = [](const std::vector<std::string>& pieces) {
        std::string text;
        for (const std::string& piece : pieces) text += piece;
        return text;
    };
    const std::vector<std::string> one = positions_text(particles);
    ASSERT_EQ(one.size(), 1u);
    std::istringstream lines(one[0]);
    std::vector<std::size_t> by_id(particles.size());
    std::iota(by_id.begin(), by_id.end(), std::size_t{0});
    std::sort(by_id.begin(), by_id.end(),
              [&](std::size_t a, std::size_t b) { return particles.id[a] < particles.id[b]; });
    std::string x, y;
    for (const std::size_t k : by_id) {
        ASSERT_TRUE(lines >> x >> y);
        ASSERT_EQ(std::strtod(x.c_str(), nullptr), particles.x[k]);
        ASSERT_EQ(std::strtod(y.c_str(), nullptr), particles.y[k]);
    }
    EXPECT_FALSE(lines >> x);
    const std::vector<std::string> three = positions_text(particles, {.threads = 3, .minimum_share = 1});
    EXPECT_EQ(three.size(), 3u);
    EXPECT_EQ(joined(three), one[0]);
}

}  // namespace
}  // namespace sph
