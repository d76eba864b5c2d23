// Numbers in the files: the shortest text that reads back as the same double, so that a file is
// exact and as short as exactness allows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "sph/io/number_format.hpp"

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

}  // namespace
}  // namespace sph
