#include "sph/parallel/decomposition.hpp"

#include <algorithm>
#include <stdexcept>

namespace sph {
namespace {

std::vector<int> even_cuts(int parts, int length) {
    std::vector<int> cuts(parts + 1);
    for (int p = 0; p <= parts; ++p) cuts[p] = static_cast<int>(static_cast<long>(length) * p / parts);
    return cuts;
}

bool valid_cuts(const std::vector<int>& cuts, int length) {
    return cuts.size() >= 2 && cuts.front() == 0 && cuts.back() == length && std::is_sorted(cuts.begin(), cuts.end());
}

}  // namespace

BlockDecomposition::BlockDecomposition(int ranks, int columns, int rows) : rows_(rows) {
    set_cuts(even_cuts(ranks, columns), std::vector<std::vector<int>>(ranks, {0, rows}));
}

void BlockDecomposition::set_cuts(std::vector<int> column_cuts, std::vector<std::vector<int>> row_cuts) {
    const int columns = column_cuts.empty() ? 0 : column_cuts.back();
    if (!valid_cuts(column_cuts, columns) || row_cuts.size() + 1 != column_cuts.size()) {
        throw std::logic_error("column cuts must run from 0 to the last column, never decreasing, one strip each");
    }
    for (const auto& cuts : row_cuts) {
        if (!valid_cuts(cuts, rows_) || cuts.size() != row_cuts.front().size()) {
            throw std::logic_error("row cuts must run from 0 to the last row, never decreasing, as many in every strip");
        }
    }
    column_cuts_ = std::move(column_cuts);
    row_cuts_ = std::move(row_cuts);
    const int strip_count = strips(), per_strip = blocks_per_strip();
    strip_of_column_.assign(columns, 0);
    blocks_.assign(strip_count * per_strip, {});
    for (int s = 0; s < strip_count; ++s) {
        for (int c = column_cuts_[s]; c < column_cuts_[s + 1]; ++c) strip_of_column_[c] = s;
        for (int b = 0; b < per_strip; ++b) {
            blocks_[s * per_strip + b] = {column_cuts_[s], column_cuts_[s + 1], row_cuts_[s][b], row_cuts_[s][b + 1]};
        }
    }
    // Two cells around each block: the ring a particle may reach in the exchange after it was
    // last binned, and the ring around that, whose owners need it as halo there. A block owns a
    // cell within two of r's exactly when it meets r's block grown by two cells each way, so the
    // search runs over the strips and blocks, never over the cells.
    neighbours_.assign(ranks(), {});
    for (int r = 0; r < ranks(); ++r) {
        const CellBlock& own = blocks_[r];
        if (own.empty()) continue;
        const CellBlock grown{std::max(own.column_begin - 2, 0), std::min(own.column_end + 2, columns),
                              std::max(own.row_begin - 2, 0), std::min(own.row_end + 2, rows_)};
        for (int s = strip_of_column_[grown.column_begin]; s < strip_count; ++s) {
            if (column_cuts_[s] >= grown.column_end) break;
            for (int b = 0; b < per_strip; ++b) {
                const int rank = s * per_strip + b;
                const CellBlock& other = blocks_[rank];
                if (rank != r && !other.empty() && other.row_begin < grown.row_end && other.row_end > grown.row_begin &&
                    other.column_begin < grown.column_end && other.column_end > grown.column_begin) {
                    neighbours_[r].push_back(rank);
                }
            }
        }
    }
}

RankSet BlockDecomposition::halo_ranks(int column, int row) const {
    const int self = owner(column, row);
    RankSet set;
    for (int r = std::max(row - 1, 0); r <= std::min(row + 1, rows_ - 1); ++r) {
        for (int c = std::max(column - 1, 0); c <= std::min(column + 1, columns() - 1); ++c) {
            const int rank = owner(c, r);
            if (rank != self && std::find(set.begin(), set.end(), rank) == set.end()) set.ranks[set.count++] = rank;
        }
    }
    return set;
}

std::vector<int> BlockDecomposition::balanced_cuts(const std::vector<std::int64_t>& counts, int parts) {
    const int length = static_cast<int>(counts.size());
    std::vector<std::int64_t> before(length + 1, 0);  // the count in [0, c)
    for (int c = 0; c < length; ++c) before[c + 1] = before[c] + counts[c];
    const double total = static_cast<double>(before.back());
    std::vector<int> cuts(parts + 1, 0);
    cuts[parts] = length;
    for (int p = 1; p < parts; ++p) {
        const double target = total * p / parts;
        // First cut with at least `target` to its left, or the one before if closer.
        int c = static_cast<int>(std::lower_bound(before.begin(), before.end(), target,
                                                  [](std::int64_t n, double t) { return static_cast<double>(n) < t; }) -
                                 before.begin());
        c = std::min(c, length);
        if (c > 0 && target - static_cast<double>(before[c - 1]) < static_cast<double>(before[c]) - target) --c;
        cuts[p] = std::max(c, cuts[p - 1]);
    }
    return cuts;
}

}  // namespace sph
