#pragma once
// An order-independent, exact floating-point sum. Every double is added as an exact integer
// multiple of 2^-1074 into 32-bit limbs, so the result (rounded once, to nearest) is the same bits
// whatever the order of the terms or how they are split among MPI ranks. That is how the mass
// rescaling and the energies stay bitwise identical on any number of ranks (model.md).

#include <array>
#include <bit>
#include <cstdint>

namespace sph {

class ExactSum {
public:
    /// 2098 bits cover every finite double's magnitude; two spare limbs take the carries.
    static constexpr int limb_count = 68;
    using Limbs = std::array<std::int64_t, limb_count>;

    void add(double value);
    /// Adds another accumulator (for example another rank's) exactly.
    void merge(const ExactSum& other);
    /// The exact sum rounded to the nearest double; NaN if a non-finite term was added.
    double value() const;

    /// Raw state, for reductions through Comm: limbs are summed element-wise, the flag is or-ed.
    /// Carried, so that every limb but the last is below 2^32 and sums over ranks cannot overflow.
    Limbs limbs() const;
    bool saw_non_finite() const { return non_finite_; }
    static ExactSum from_raw(const Limbs& limbs, bool non_finite);

private:
    // Each limb receives at most 2^32 per add; carrying every 2^30 adds keeps int64 from overflowing.
    static constexpr std::uint32_t adds_between_carries = 1u << 30;
    void carry();

    Limbs limbs_{};
    std::uint32_t adds_since_carry_ = 0;
    bool non_finite_ = false;
};

// Inline: the energies add two terms per particle every step.
inline void ExactSum::add(double value) {
    const auto bits = std::bit_cast<std::uint64_t>(value);
    const auto biased_exponent = static_cast<int>((bits >> 52) & 0x7ff);
    std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
    if (biased_exponent == 0x7ff) {
        non_finite_ = true;
        return;
    }
    if (mantissa == 0 && biased_exponent == 0) return;  // +0 and -0
    // value = +-mantissa * 2^(shift - 1074), shift = bit offset of the mantissa's lowest bit.
    int shift = 0;
    if (biased_exponent != 0) {
        mantissa |= std::uint64_t{1} << 52;
        shift = biased_exponent - 1;
    }
    __extension__ const unsigned __int128 wide = static_cast<unsigned __int128>(mantissa) << (shift % 32);
    const int limb = shift / 32;
    const std::int64_t sign = (bits >> 63) ? -1 : 1;
    limbs_[limb] += sign * static_cast<std::int64_t>(wide & 0xffffffffu);
    limbs_[limb + 1] += sign * static_cast<std::int64_t>((wide >> 32) & 0xffffffffu);
    limbs_[limb + 2] += sign * static_cast<std::int64_t>(wide >> 64);
    if (++adds_since_carry_ == adds_between_carries) carry();
}

}  // namespace sph
