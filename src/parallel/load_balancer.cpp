#include "sph/parallel/load_balancer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph {

LoadBalancer::LoadBalancer(Comm& comm, int columns, int rows) : comm_(comm), blocks_(comm.size(), columns, rows) {}

void LoadBalancer::place(const Particles& particles, const std::vector<std::uint8_t>& owned, const CellGrid& grid) {
    rebalance(particles, owned, grid, /*only_if_better=*/false);
}

bool LoadBalancer::check(long step, std::size_t owned_count, std::size_t global_count, const Particles& particles,
                         const std::vector<std::uint8_t>& owned, const CellGrid& grid) {
    if (comm_.size() == 1 || step % check_interval != 0) return false;
    const double most = comm_.max_all(static_cast<double>(owned_count));
    const double mean = static_cast<double>(global_count) / comm_.size();
    balance_.last_imbalance = mean > 0 ? most / mean : 1.0;
    imbalance_sum_ += balance_.last_imbalance;
    // The store holds last step's owned particles and halo copies.
    std::int64_t slots[] = {static_cast<std::int64_t>(particles.size() - owned_count),
                            static_cast<std::int64_t>(particles.size())};
    comm_.sum_all(slots);
    halo_sum_ += slots[1] > 0 ? static_cast<double>(slots[0]) / static_cast<double>(slots[1]) : 0.0;
    ++checks_;
    balance_.mean_imbalance = imbalance_sum_ / static_cast<double>(checks_);
    balance_.halo_fraction = halo_sum_ / static_cast<double>(checks_);
    // No cut can do better than ceil(N / P) on the busiest rank.
    const double ideal = std::ceil(mean);
    if (balance_.last_imbalance > threshold && most > ideal && rebalance(particles, owned, grid, /*only_if_better=*/true)) {
        ++balance_.rebalances;
        return true;
    }
    return false;
}

namespace {

// The first and one past the last non-empty entry.
std::pair<int, int> extent(const std::int64_t* counts, int length) {
    int first = 0, last = length;
    while (first < length && counts[first] == 0) ++first;
    while (last > first && counts[last - 1] == 0) --last;
    return {first, last};
}

// Strips for `ranks` blocks over particles spanning `width` x `height` cells: the layout whose cuts
// are shortest in total ((strips - 1) cuts of the height, strips x (blocks - 1) of a strip's width),
// among those that give every block at least one column and one row; plain strips on a tie.
int strips_for(int ranks, int width, int height) {
    int best = ranks;
    double shortest = std::numeric_limits<double>::infinity();
    for (int strips = ranks; strips >= 1; --strips) {
        if (ranks % strips != 0) continue;
        const int blocks = ranks / strips;
        if ((strips > width || blocks > height) && strips != ranks) continue;
        const double length = static_cast<double>(strips - 1) * height + static_cast<double>(blocks - 1) * width;
        if (length < shortest) {
            shortest = length;
            best = strips;
        }
    }
    return best;
}

}  // namespace

bool LoadBalancer::rebalance(const Particles& particles, const std::vector<std::uint8_t>& owned,
                             const CellGrid& grid, bool only_if_better) {
    const int columns = blocks_.columns(), rows = blocks_.rows(), ranks = comm_.size();
    // Particles per column, per row, and per block of the present cuts, over every rank: one
    // reduction. The present cuts are scored where the particles are now, as the new ones are.
    const std::size_t per_row = static_cast<std::size_t>(columns), per_block = per_row + rows;
    std::vector<std::int64_t> histogram(per_block + ranks, 0);
    for (std::size_t k = 0; k < particles.size(); ++k) {
        if (!owned[k]) continue;
        const int column = grid.column_of(particles.x[k]), row = grid.row_of(particles.y[k]);
        ++histogram[column];
        ++histogram[per_row + row];
        ++histogram[per_block + blocks_.owner(column, row)];
    }
    comm_.sum_all(histogram);
    const std::int64_t busiest_now = *std::max_element(histogram.begin() + per_block, histogram.end());
    const auto [first_column, last_column] = extent(histogram.data(), columns);
    const auto [first_row, last_row] = extent(histogram.data() + per_row, rows);
    const int strips = strips_for(ranks, last_column - first_column, last_row - first_row);
    const int blocks = ranks / strips;
    auto column_cuts = BlockDecomposition::balanced_cuts({histogram.begin(), histogram.begin() + columns}, strips);
    // Particles per row in each strip (a second reduction, when the strips are cut), then cuts at
    // their quantiles. Rows go in groups when strips x rows would pass max_strip_rows counts, so
    // that a box of 1e5 rows cut into many strips costs megabytes, not gigabytes; the cuts then
    // fall on group boundaries.
    constexpr std::int64_t max_strip_rows = 1 << 20;
    const int group = static_cast<int>(std::max<std::int64_t>(
        1, (static_cast<std::int64_t>(strips) * rows + max_strip_rows - 1) / max_strip_rows));
    const int groups = (rows + group - 1) / group;
    std::vector<std::int64_t> per_strip_group(blocks > 1 ? static_cast<std::size_t>(strips) * groups : 0, 0);
    if (blocks > 1) {
        for (std::size_t k = 0; k < particles.size(); ++k) {
            if (!owned[k]) continue;
            const int column = grid.column_of(particles.x[k]);
            const auto strip = std::upper_bound(column_cuts.begin(), column_cuts.end(), column) - column_cuts.begin() - 1;
            ++per_strip_group[static_cast<std::size_t>(strip) * groups + grid.row_of(particles.y[k]) / group];
        }
        comm_.sum_all(per_strip_group);
    }
    std::vector<std::vector<int>> row_cuts(strips, std::vector<int>{0, rows});
    std::int64_t busiest = 0;
    for (int s = 0; s < strips; ++s) {
        if (blocks == 1) {
            std::int64_t held = 0;
            for (int c = column_cuts[s]; c < column_cuts[s + 1]; ++c) held += histogram[c];
            busiest = std::max(busiest, held);
            continue;
        }
        const auto strip_groups = per_strip_group.begin() + static_cast<std::ptrdiff_t>(s) * groups;
        const auto cuts = BlockDecomposition::balanced_cuts({strip_groups, strip_groups + groups}, blocks);
        row_cuts[s].assign(blocks + 1, rows);
        for (int b = 0; b < blocks; ++b) {
            row_cuts[s][b] = std::min(cuts[b] * group, rows);
            std::int64_t held = 0;
            for (int g = cuts[b]; g < cuts[b + 1]; ++g) held += strip_groups[g];
            busiest = std::max(busiest, held);
        }
    }
    if (only_if_better && busiest >= busiest_now) return false;
    blocks_.set_cuts(std::move(column_cuts), std::move(row_cuts));
    return true;
}

}  // namespace sph
