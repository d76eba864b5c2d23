#pragma once
// Vertical strips of whole cell columns, one per rank, cut at quantiles of the particle count
// (most scenes leave most of the box empty, so equal areas would be far from equal work).
// Cuts on column boundaries make a halo of whole cells: every cell next to a strip holds, on the
// strip's rank, exactly the particles it holds globally, which keeps every neighbour sum identical
// on any number of ranks.

#include <cstdint>
#include <vector>

namespace sph {

class StripDecomposition {
public:
    /// `ranks` strips over `columns` global cell columns; initially equal widths.
    StripDecomposition(int ranks, int columns);

    int ranks() const { return static_cast<int>(cuts_.size()) - 1; }
    int columns() const { return cuts_.back(); }
    /// Rank r owns the columns [cut(r), cut(r + 1)).
    int cut(int r) const { return cuts_[r]; }
    const std::vector<int>& cuts() const { return cuts_; }
    int owner_of_column(int column) const { return owner_[column]; }

    /// Ranks that need the particles of `column` as halo: those that own a column next to it
    /// (never the column's owner).
    const std::vector<int>& halo_ranks(int column) const { return halo_ranks_[column]; }
    /// The ranks of the nearest non-empty strips on either side of rank r's, in increasing rank
    /// order (none for an empty strip). The relation is symmetric, and every halo rank of a
    /// column r owns is among them.
    const std::vector<int>& neighbours(int r) const { return neighbours_[r]; }

    /// Cuts at the count quantiles of a global histogram of particles per column.
    static std::vector<int> balanced_cuts(const std::vector<std::int64_t>& per_column, int ranks);
    /// The largest number of particles one rank would own with `cuts`.
    static std::int64_t busiest(const std::vector<std::int64_t>& per_column, const std::vector<int>& cuts);

    void set_cuts(std::vector<int> cuts);

private:
    std::vector<int> cuts_;                     // size ranks + 1, cuts_[0] = 0, cuts_.back() = columns
    std::vector<int> owner_;                    // per column
    std::vector<std::vector<int>> halo_ranks_;  // per column
    std::vector<std::vector<int>> neighbours_;  // per rank
};

}  // namespace sph
