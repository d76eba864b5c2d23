#include "sph/parallel/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sph {

StripDecomposition::StripDecomposition(int ranks, int columns) {
    std::vector<int> cuts(ranks + 1);
    for (int r = 0; r <= ranks; ++r) cuts[r] = static_cast<int>(static_cast<long>(columns) * r / ranks);
    set_cuts(std::move(cuts));
}

void StripDecomposition::set_cuts(std::vector<int> cuts) {
    if (cuts.size() < 2 || cuts.front() != 0 || !std::is_sorted(cuts.begin(), cuts.end())) {
        throw std::logic_error("strip cuts must start at 0 and never decrease");
    }
    cuts_ = std::move(cuts);
    const int columns = cuts_.back();
    owner_.assign(columns, 0);
    for (int r = 0; r < ranks(); ++r) {
        for (int c = cuts_[r]; c < cuts_[r + 1]; ++c) owner_[c] = r;
    }
    halo_ranks_.assign(columns, {});
    for (int r = 0; r < ranks(); ++r) {
        if (cuts_[r] == cuts_[r + 1]) continue;  // an empty strip computes nothing and needs no halo
        for (const int c : {cuts_[r] - 1, cuts_[r + 1]}) {
            if (c >= 0 && c < columns) halo_ranks_[c].push_back(r);
        }
    }
    neighbours_.assign(ranks(), {});
    for (int r = 0; r < ranks(); ++r) {
        if (cuts_[r] == cuts_[r + 1]) continue;
        // The columns just outside the strip belong to the nearest non-empty strips (empty ones
        // own no column), and strips run in rank order: left has the lower rank.
        if (cuts_[r] > 0) neighbours_[r].push_back(owner_[cuts_[r] - 1]);
        if (cuts_[r + 1] < columns) neighbours_[r].push_back(owner_[cuts_[r + 1]]);
    }
}

std::vector<int> StripDecomposition::balanced_cuts(const std::vector<std::int64_t>& per_column, int ranks) {
    const int columns = static_cast<int>(per_column.size());
    std::vector<std::int64_t> before(columns + 1, 0);  // particles in columns [0, c)
    for (int c = 0; c < columns; ++c) before[c + 1] = before[c] + per_column[c];
    const double total = static_cast<double>(before.back());
    std::vector<int> cuts(ranks + 1, 0);
    cuts[ranks] = columns;
    for (int r = 1; r < ranks; ++r) {
        const double target = total * r / ranks;
        // First cut with at least `target` particles to its left, or the one before if closer.
        int c = static_cast<int>(std::lower_bound(before.begin(), before.end(), target,
                                                  [](std::int64_t n, double t) { return static_cast<double>(n) < t; }) -
                                 before.begin());
        c = std::min(c, columns);
        if (c > 0 && target - static_cast<double>(before[c - 1]) < static_cast<double>(before[c]) - target) --c;
        cuts[r] = std::max(c, cuts[r - 1]);
    }
    return cuts;
}

std::int64_t StripDecomposition::busiest(const std::vector<std::int64_t>& per_column, const std::vector<int>& cuts) {
    std::int64_t most = 0;
    for (std::size_t r = 0; r + 1 < cuts.size(); ++r) {
        std::int64_t owned = 0;
        for (int c = cuts[r]; c < cuts[r + 1]; ++c) owned += per_column[c];
        most = std::max(most, owned);
    }
    return most;
}

}  // namespace sph
