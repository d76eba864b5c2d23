#pragma once
// Rectangles of whole cells, one per rank: the domain's columns cut into strips, and each strip's
// rows cut into blocks, both at quantiles of the particle count (most scenes leave most of the box
// empty, so equal areas would be far from equal work). With one block per strip these are the
// vertical strips of a 1-D decomposition; more blocks per strip keep each rank's halo, its ring of
// cells, short when there are more ranks than a strip can usefully be cut into.
// Cuts on cell boundaries make a halo of whole cells: every cell next to a block holds, on the
// block's rank, exactly the particles it holds globally, which keeps every neighbour sum identical
// on any number of ranks.

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace sph {

/// Cells [column_begin, column_end) x [row_begin, row_end).
struct CellBlock {
    int column_begin = 0, column_end = 0, row_begin = 0, row_end = 0;
    bool empty() const { return column_begin >= column_end || row_begin >= row_end; }
    bool contains(int column, int row) const {
        return column >= column_begin && column < column_end && row >= row_begin && row < row_end;
    }
};

/// Up to the 8 ranks around one cell.
struct RankSet {
    std::array<int, 8> ranks{};
    int count = 0;
    const int* begin() const { return ranks.data(); }
    const int* end() const { return ranks.data() + count; }
};

class BlockDecomposition {
public:
    /// `ranks` blocks over `columns` x `rows` cells: initially strips of equal widths.
    BlockDecomposition(int ranks, int columns, int rows);

    int ranks() const { return strips() * blocks_per_strip(); }
    int columns() const { return column_cuts_.back(); }
    int rows() const { return rows_; }
    int strips() const { return static_cast<int>(column_cuts_.size()) - 1; }
    int blocks_per_strip() const { return static_cast<int>(row_cuts_.front().size()) - 1; }
    /// Strip s owns the columns [column_cuts()[s], column_cuts()[s + 1]); its block b the rows
    /// [row_cuts(s)[b], row_cuts(s)[b + 1]), and rank s x blocks_per_strip() + b owns that block.
    const std::vector<int>& column_cuts() const { return column_cuts_; }
    const std::vector<int>& row_cuts(int strip) const { return row_cuts_[strip]; }
    const CellBlock& block(int rank) const { return blocks_[rank]; }

    int owner(int column, int row) const {
        const int strip = strip_of_column_[column];
        // The last cut at or below the row starts its block (an empty block's cut repeats the
        // next one's): a search among a strip's few cuts, no table of rows.
        const std::vector<int>& cuts = row_cuts_[strip];
        const auto block = std::upper_bound(cuts.begin(), cuts.end(), row) - cuts.begin() - 1;
        return strip * blocks_per_strip() + static_cast<int>(block);
    }
    /// Ranks other than its owner that need the particles of cell (column, row) as halo: the
    /// owners of the cells around it.
    RankSet halo_ranks(int column, int row) const;
    /// The ranks owning a cell within two cells of rank r's block, in increasing order (none for an
    /// empty block): every rank that r's particles within one cell of its block, or their halo
    /// copies, can go to. The relation is symmetric.
    const std::vector<int>& neighbours(int r) const { return neighbours_[r]; }

    /// `row_cuts` has one list per strip, each with the same number of blocks.
    void set_cuts(std::vector<int> column_cuts, std::vector<std::vector<int>> row_cuts);

    /// Cuts into `parts` at the count quantiles of a histogram.
    static std::vector<int> balanced_cuts(const std::vector<std::int64_t>& counts, int parts);

private:
    int rows_;
    std::vector<int> column_cuts_;               // strips + 1, from 0 to columns
    std::vector<std::vector<int>> row_cuts_;     // per strip, blocks + 1, from 0 to rows
    std::vector<int> strip_of_column_;           // per column
    std::vector<CellBlock> blocks_;              // per rank
    std::vector<std::vector<int>> neighbours_;   // per rank
};

}  // namespace sph
