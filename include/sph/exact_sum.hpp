#pragma once
// An order-independent, exact floating-point sum. Every double is added as an exact integer
// multiple of 2^-1074 into 32-bit limbs, so the result (rounded once, to nearest) is the same bits
// whatever the order of the terms or how they are split among MPI ranks. That is how the mass
// rescaling and the energies stay bitwise identical on any number of ranks (model.md).

#include <array>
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
    const Limbs& limbs() const { return limbs_; }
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

}  // namespace sph
