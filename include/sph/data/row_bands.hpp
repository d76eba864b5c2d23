#pragma once
// The pair passes shared among threads: the occupied cells cut into bands of whole cell rows, each
// band one thread's share, with the pairs its particles list (pair_list.hpp).
//
// Why the bits stay the same on any number of threads: a pair spans at most one row, so a band's
// particles have partners below them only in the band itself and in the last row of the band
// before. Each band first gives its particles the terms of those partners in the band before, in
// the order a single pass would (increasing slot of the partner below), then visits its own
// cells. The band before gives the next band's particles nothing. Every particle then receives
// the same additions in the same order as in one pass over all cells.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "sph/data/cell_grid.hpp"
#include "sph/data/pair_list.hpp"
#include "sph/data/thread_shares.hpp"

namespace sph {

struct RowBand {
    std::uint32_t first_cell = 0, end_cell = 0;  ///< its cells: [first_cell, end_cell) of CellGrid::cells
    std::uint32_t last_row_cell = 0;             ///< the first cell of its last row
    IndexRange slots{0, 0};                      ///< its particles, those of its cells
    std::uint32_t last_row_slot = 0;             ///< the first particle of its last row
    PairList pairs;                              ///< its particles' partners; `first` counts from slots.begin
};

class RowBands {
public:
    /// As many bands as `threading` allows (shares_for).
    explicit RowBands(const Threading& threading = {}) : threading_(threading) {}

    /// Bands of whole rows of the grid's cells, as many as `threading` allows and there are
    /// rows, with about equal particle counts. The pair lists keep their storage between calls.
    void split(const CellGrid& grid);

    const Threading& threading() const { return threading_; }
    /// For every stage from now on (the next split makes the bands); the results do not depend
    /// on it (above).
    void set_threads(std::size_t threads) { threading_.threads = threads; }

    std::size_t size() const { return count_; }
    RowBand& operator[](std::size_t b) { return bands_[b]; }
    const RowBand& operator[](std::size_t b) const { return bands_[b]; }

    /// Runs body(b) for every band, band b on thread b (run_shares).
    void for_each(const std::function<void(std::size_t)>& body) const;

private:
    Threading threading_;
    std::vector<RowBand> bands_ = std::vector<RowBand>(1);
    std::vector<std::uint32_t> cuts_;  // the first cell of each band, and the end of the last
    std::size_t count_ = 1;
};

}  // namespace sph
