#include "sph/data/exact_sum.hpp"

#include <bit>
#include <cmath>
#include <limits>

namespace sph {
namespace {
// 128-bit integers are a GCC/Clang extension; they hold a shifted 53-bit mantissa without loss.
__extension__ using Uint128 = unsigned __int128;
}  // namespace

void ExactSum::carry() {
    // Leaves every limb but the last in [0, 2^32); the last keeps the sign.
    for (int i = 0; i + 1 < limb_count; ++i) {
        const std::int64_t low = limbs_[i] & 0xffffffff;
        limbs_[i + 1] += (limbs_[i] - low) / (std::int64_t{1} << 32);
        limbs_[i] = low;
    }
    adds_since_carry_ = 0;
}

void ExactSum::merge(const ExactSum& other) {
    ExactSum normalised = other;
    normalised.carry();
    carry();
    for (int i = 0; i < limb_count; ++i) limbs_[i] += normalised.limbs_[i];
    non_finite_ = non_finite_ || other.non_finite_;
}

ExactSum::Limbs ExactSum::limbs() const {
    ExactSum carried = *this;
    carried.carry();
    return carried.limbs_;
}

ExactSum ExactSum::from_raw(const Limbs& limbs, bool non_finite) {
    ExactSum sum;
    sum.limbs_ = limbs;
    sum.non_finite_ = non_finite;
    sum.carry();
    return sum;
}

double ExactSum::value() const {
    if (non_finite_) return std::numeric_limits<double>::quiet_NaN();
    ExactSum exact = *this;
    exact.carry();
    Limbs& l = exact.limbs_;
    const bool negative = l[limb_count - 1] < 0;
    if (negative) {  // two's complement over the limbs gives the magnitude
        std::int64_t borrow = 0;
        for (int i = 0; i < limb_count; ++i) {
            std::int64_t v = -l[i] - borrow;
            borrow = 0;
            if (i + 1 < limb_count && v < 0) {
                v += std::int64_t{1} << 32;
                borrow = 1;
            }
            l[i] = v;
        }
    }
    int top = limb_count - 1;
    while (top >= 0 && l[top] == 0) --top;
    if (top < 0) return 0.0;
    // The top three limbs hold at least 65 significant bits; any lower bit only matters as a
    // "sticky" bit for rounding, so one set bit at the bottom stands for all of them.
    const int low = top >= 2 ? top - 2 : 0;
    Uint128 head = 0;
    for (int i = top; i >= low; --i) head = (head << 32) | static_cast<std::uint64_t>(l[i]);
    bool sticky = false;
    for (int i = 0; i < low; ++i) sticky = sticky || l[i] != 0;
    if (sticky) head |= 1;
    const double magnitude = std::ldexp(static_cast<double>(head), 32 * low - 1074);
    return negative ? -magnitude : magnitude;
}

}  // namespace sph
