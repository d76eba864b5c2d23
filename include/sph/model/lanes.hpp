#pragma once
// Two doubles in one register (GCC's vector extension; SSE2, so any x86-64 has it): the pair loops
// take two candidates at a time where the candidates are consecutive slots. Every operation on
// lanes is the scalar operation lane by lane, correctly rounded the same way (no contraction into
// fused multiply-adds: CMakeLists.txt), so a loop on lanes gives the bits of the loop on doubles.

#include <cmath>
#include <cstdint>
#include <cstring>

namespace sph {

using Lanes = double __attribute__((vector_size(16)));
/// A comparison of lanes: all bits set in a lane where it holds, none where it does not.
using LaneMask = std::int64_t __attribute__((vector_size(16)));
inline constexpr std::uint32_t lane_count = sizeof(Lanes) / sizeof(double);

/// values[0], values[1]: no alignment needed.
inline Lanes load_lanes(const double* values) {
    Lanes lanes;
    std::memcpy(&lanes, values, sizeof lanes);
    return lanes;
}
inline void store_lanes(double* values, Lanes lanes) {
    std::memcpy(values, &lanes, sizeof lanes);
}

/// keep_if (kernels.hpp) lane by lane.
inline Lanes keep_if(LaneMask keep, Lanes value) {
    return reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(value) & keep);
}

/// `yes` where `mask` is set, `no` elsewhere: three bitwise operations (a vector ?: first tests
/// the mask against zero, which SSE2 has no instruction for).
inline LaneMask select(LaneMask mask, LaneMask yes, LaneMask no) {
    return (mask & yes) | (~mask & no);
}
inline Lanes select(LaneMask mask, Lanes yes, Lanes no) {
    return reinterpret_cast<Lanes>(select(mask, reinterpret_cast<LaneMask>(yes), reinterpret_cast<LaneMask>(no)));
}

/// std::max(a, b) and std::min(a, b) lane by lane, NaN and signed zeros included: (a < b) ? b : a
/// and (b < a) ? b : a are what maxpd b, a and minpd b, a choose.
inline Lanes max_of(Lanes a, Lanes b) {
#if defined(__SSE2__)
    return __builtin_ia32_maxpd(b, a);
#else
    return select(a < b, b, a);
#endif
}
inline Lanes min_of(Lanes a, Lanes b) {
#if defined(__SSE2__)
    return __builtin_ia32_minpd(b, a);
#else
    return select(b < a, b, a);
#endif
}

/// The square root of a double or of each lane (one sqrtpd: -fno-math-errno).
inline double square_root(double value) {
    return std::sqrt(value);
}
inline Lanes square_root(Lanes value) {
    Lanes root;
    for (std::uint32_t lane = 0; lane < lane_count; ++lane) root[lane] = std::sqrt(value[lane]);
    return root;
}

}  // namespace sph
