#pragma once
// The four ways a run steps (two schemes, two step modes), as test parameters with readable names.
// Test code only.

#include <gtest/gtest.h>

#include <ostream>
#include <string>

namespace sph::testing {

struct SchemeCase {
    const char* scheme;
    const char* mode;
};
inline void PrintTo(const SchemeCase& c, std::ostream* out) { *out << c.scheme << ", " << c.mode; }

/// Every scheme in every step mode.
inline auto every_scheme_and_mode() {
    return ::testing::Values(SchemeCase{"coursework", "fixed"}, SchemeCase{"coursework", "adaptive"},
                             SchemeCase{"second-order", "fixed"}, SchemeCase{"second-order", "adaptive"});
}

/// A test name for the case: "second_order_adaptive".
inline std::string scheme_case_name(const ::testing::TestParamInfo<SchemeCase>& info) {
    std::string name = std::string(info.param.scheme) + "_" + info.param.mode;
    for (char& c : name) c = c == '-' ? '_' : c;
    return name;
}

}  // namespace sph::testing
