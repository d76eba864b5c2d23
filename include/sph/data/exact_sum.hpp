#pragma once
// An order-independent, exact floating-point sum. Every double is added as an exact integer
// multiple of 2^-1074 into 32-bit limbs, so the result (rounded once, to nearest) is the same bits
// whatever the order of the terms or how they are split among MPI ranks. That is how the mass
// rescaling and the energies stay bitwise identical on any number of ranks (model.md).

#include <algorithm>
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
    /// A finite double as an integer multiple of 2^(shift - 1074): its signed mantissa (with the
    /// implicit bit of a normal number) and the shift of its biased exponent.
    static std::int64_t signed_mantissa(std::uint64_t bits, unsigned biased_exponent) {
        const auto magnitude = static_cast<std::int64_t>((bits & ((std::uint64_t{1} << 52) - 1)) |
                                                         (static_cast<std::uint64_t>(biased_exponent != 0) << 52));
        const std::int64_t negative = -static_cast<std::int64_t>(bits >> 63);  // 0 or all ones
        return (magnitude ^ negative) - negative;
    }
    static int shift_of(unsigned biased_exponent) {
        return biased_exponent == 0 ? 0 : static_cast<int>(biased_exponent) - 1;
    }
    /// Adds multiple * 2^(shift - 1074) exactly, |multiple| < 2^63, 0 <= shift < 2046: a double is
    /// its signed integer mantissa at the shift of its exponent.
    void add_multiple(std::int64_t multiple, int shift);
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

inline void ExactSum::add_multiple(std::int64_t multiple, int shift) {
    const std::int64_t sign = multiple < 0 ? -1 : 1;
    const std::uint64_t magnitude = multiple < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(multiple)
                                                 : static_cast<std::uint64_t>(multiple);
    __extension__ const unsigned __int128 wide = static_cast<unsigned __int128>(magnitude) << (shift % 32);
    const int limb = shift / 32;
    limbs_[limb] += sign * static_cast<std::int64_t>(wide & 0xffffffffu);
    limbs_[limb + 1] += sign * static_cast<std::int64_t>((wide >> 32) & 0xffffffffu);
    limbs_[limb + 2] += sign * static_cast<std::int64_t>(wide >> 64);
    if (++adds_since_carry_ == adds_between_carries) carry();
}

inline void ExactSum::add(double value) {
    const auto bits = std::bit_cast<std::uint64_t>(value);
    const auto biased_exponent = static_cast<unsigned>((bits >> 52) & 0x7ff);
    if (biased_exponent == 0x7ff) {
        non_finite_ = true;
        return;
    }
    if ((bits << 1) == 0) return;  // +0 and -0
    add_multiple(signed_mantissa(bits, biased_exponent), shift_of(biased_exponent));
}

/// Many terms into an ExactSum, at a few operations each, for the loops that add one or two terms
/// per particle every step. A term's integer mantissa goes into a 64-bit bin of its sign and
/// exponent (the top 12 bits of the double); integer additions are exact and their order does not
/// matter, so the bins, added into the ExactSum every batch_size terms and at the end, give the
/// same exact sum as adding every term to the ExactSum.
///
/// The bins in use are one run of normal exponents of one sign, so that a term in it needs no
/// test of its exponent or sign: its bin index, one comparison, a mask and the bin's addition.
/// Zeros, subnormals, infinities, NaN and terms of the other sign go to the ExactSum one by one:
/// exact too, at a few times the cost. The loops that use this add terms of one sign.
class ExactSumBins {
public:
    ExactSumBins() {}  // the bins are set as the exponents seen reach them: 32 kB are not cleared per use

    /// The terms the bins take before they are emptied into the sum: below 2^53 each, 1024 of them
    /// stay below 2^63.
    static constexpr std::uint32_t batch_size = 1024;

    void add(double value) {
        add_to_batch(value);
        if (++pending_ == batch_size) empty_bins();
    }
    /// add without counting, for a loop that counts for itself: at most batch_size terms, and no
    /// add, from the start or the last end_batch to the next. A count kept here lives in memory,
    /// and each add would wait for the one before to store it.
    void add_to_batch(double value) {
        const auto bits = std::bit_cast<std::uint64_t>(value);
        const auto bin = static_cast<unsigned>(bits >> 52);
        // One unsigned comparison: a bin below lowest_ wraps round to a large difference.
        if (bin - lowest_ > span_) [[unlikely]] {
            add_outside(value);
            return;
        }
        bins_[bin] += (bits & mantissa_bits) | implicit_bit;
    }
    void end_batch() { empty_bins(); }
    /// The exact sum of every term added so far.
    const ExactSum& sum() {
        empty_bins();
        return sum_;
    }

private:
    static constexpr std::uint64_t mantissa_bits = (std::uint64_t{1} << 52) - 1, implicit_bit = std::uint64_t{1} << 52;
    static constexpr unsigned sign_bin = 0x800, exponents = 0x7ff;
    // No bin is in use: lowest_ is past every bin, so that no term's difference is within span_.
    static constexpr unsigned no_bins = 0x1000;

    // A term outside the bins in use: the first normal one of a batch starts them, one of their
    // sign widens them (clearing the bins between), any other goes to the sum as it is.
    [[gnu::noinline]] void add_outside(double value) {
        const auto bin = static_cast<unsigned>(std::bit_cast<std::uint64_t>(value) >> 52);
        const unsigned exponent = bin & exponents;
        if (exponent == 0 || exponent == exponents || (lowest_ != no_bins && (bin ^ lowest_) & sign_bin)) {
            sum_.add(value);
            return;
        }
        if (lowest_ == no_bins) {
            lowest_ = bin;
            span_ = 0;
            bins_[bin] = 0;
        } else {
            const unsigned highest = lowest_ + span_;
            for (unsigned b = bin; b < lowest_; ++b) bins_[b] = 0;
            for (unsigned b = highest + 1; b <= bin; ++b) bins_[b] = 0;
            lowest_ = std::min(lowest_, bin);
            span_ = std::max(highest, bin) - lowest_;
        }
        bins_[bin] += (std::bit_cast<std::uint64_t>(value) & mantissa_bits) | implicit_bit;
    }
    [[gnu::noinline]] void empty_bins() {
        if (lowest_ != no_bins) {
            const bool negative = (lowest_ & sign_bin) != 0;
            for (unsigned b = lowest_; b <= lowest_ + span_; ++b) {
                if (bins_[b] == 0) continue;
                const auto multiple = static_cast<std::int64_t>(bins_[b]);
                sum_.add_multiple(negative ? -multiple : multiple, ExactSum::shift_of(b & exponents));
            }
        }
        lowest_ = no_bins;
        span_ = 0;
        pending_ = 0;
    }

    std::array<std::uint64_t, 0x1000> bins_;  // by sign and biased exponent; normal exponents only
    ExactSum sum_;
    unsigned lowest_ = no_bins, span_ = 0;  // the bins in use: lowest_ to lowest_ + span_
    std::uint32_t pending_ = 0;
};

}  // namespace sph
