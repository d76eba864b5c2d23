#pragma once
// The interacting pairs of one band of cell rows (row_bands.hpp), each listed once: for every
// particle i of the band, in the grid's order, the particles j > i closer than h, in increasing
// order. The density pass finds them among the
// cell grid's candidates; the force pass visits only them, and adds each pair's terms to both of
// its particles.
//
// Why the sums keep their bits: every particle's sum over its neighbours runs in increasing slot
// order (CellGrid), and the relation "j is a candidate of i and closer than h" is symmetric. When
// the pairs are visited in this list's order, a particle j receives the terms of its partners
// i < j first, in increasing i, then its own term (density), then those of its partners k > j in
// increasing k: the order of the sum over all of j's neighbours. The same additions in the same
// order give the same bits as summing each particle's neighbours on its own.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sph {

struct PairList {
    std::vector<std::size_t> first;      ///< per particle, and one past the last: where its partners start
    std::vector<std::uint32_t> partner;  ///< j for first[i] <= k < first[i + 1]; entries past first.back() are scratch
};

}  // namespace sph
