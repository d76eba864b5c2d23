#include "sph/data/cell_grid.hpp"

#include <algorithm>
#include <limits>
#include <type_traits>

namespace sph {
namespace {

// A cell's key orders cells by (row, column) as one integer; key + offset moves by columns and
// key + rows_apart * row_step by rows.
constexpr std::int64_t row_step = std::int64_t{1} << 32;

std::int64_t key_of(int column, int row) {
    return row * row_step + column;
}

// Orders the slots [begin, end) of one cell by id. Cells hold a handful of particles, mostly
// already in order from the previous step, so insertion sort is the cheap choice.
void sort_cell_by_id(std::uint32_t* slots, std::uint32_t begin, std::uint32_t end, const std::int64_t* id) {
    for (std::uint32_t k = begin + 1; k < end; ++k) {
        const std::uint32_t moving = slots[k];
        std::uint32_t slot = k;
        while (slot > begin && id[slots[slot - 1]] > id[moving]) {
            slots[slot] = slots[slot - 1];
            --slot;
        }
        slots[slot] = moving;
    }
}

}  // namespace

CellGrid::CellGrid(double h, const Domain& box)
    : inverse_cell_size_(1.0 / (h * (1.0 + 1e-12))),
      origin_x_(box.x0),
      origin_y_(box.y0),
      last_column_(static_cast<int>(box.width() * inverse_cell_size_)),
      last_row_(static_cast<int>(box.height() * inverse_cell_size_)) {}

void CellGrid::bin(Particles& particles, const std::vector<std::uint8_t>* keep, Carried carried,
                   const Threading& threading, Particles* before) {
    sort_by_cell(particles, keep, threading);
    if (before != nullptr) {
        particles.permute_keeping(order_, *before, carried, threading);
    } else {
        particles.permute(order_, scratch_, id_scratch_, carried, threading);
    }
}

void CellGrid::sort_by_cell(const Particles& particles, const std::vector<std::uint8_t>* keep,
                            const Threading& threading) {
    const std::size_t n = particles.size();
    column_of_.resize(n);
    row_of_.resize(n);
    order_.resize(n);
    // Each share of the slots finds its cells and the extent they span, then lists its kept slots
    // after those of the shares before it: the order of one pass over all slots.
    struct Extent {
        int column_min = std::numeric_limits<int>::max(), column_max = -1;
        int row_min = std::numeric_limits<int>::max(), row_max = -1;
        std::size_t kept = 0;
    };
    const EvenShares shares(n, threading);
    std::vector<Extent> extents(shares.count);
    const std::uint8_t* kept_slot = keep != nullptr ? keep->data() : nullptr;
    const double* x = particles.x.data();
    const double* y = particles.y.data();
    std::uint32_t* columns_out = column_of_.data();
    std::uint32_t* rows_out = row_of_.data();
    // In locals, the extent and the grid's constants: in memory they would be loaded and stored
    // again after every store to the arrays, which may alias them. With every slot kept (one
    // rank, no exclusions), the loop has no branch and the compiler takes particles two at a time.
    const auto find_cells = [&]<bool every_slot_kept>(std::size_t s) {
        Extent e;
        const double inverse_size = inverse_cell_size_, x0 = origin_x_, y0 = origin_y_;
        const int last_column = last_column_, last_row = last_row_;
        for (std::size_t i = shares.begin(s); i < shares.end(s); ++i) {
            if constexpr (!every_slot_kept) {
                if (kept_slot[i] == 0) continue;
                ++e.kept;
            }
            const int column = coordinate(x[i] - x0, inverse_size, last_column);
            const int row = coordinate(y[i] - y0, inverse_size, last_row);
            columns_out[i] = static_cast<std::uint32_t>(column);
            rows_out[i] = static_cast<std::uint32_t>(row);
            e.column_min = std::min(e.column_min, column);
            e.column_max = std::max(e.column_max, column);
            e.row_min = std::min(e.row_min, row);
            e.row_max = std::max(e.row_max, row);
        }
        if constexpr (every_slot_kept) e.kept = shares.end(s) - shares.begin(s);
        extents[s] = e;
    };
    run_shares(shares.count, [&](std::size_t s) {
        if (kept_slot == nullptr) {
            find_cells.template operator()<true>(s);
        } else {
            find_cells.template operator()<false>(s);
        }
    });
    Extent all;
    for (const Extent& e : extents) {
        all.column_min = std::min(all.column_min, e.column_min);
        all.column_max = std::max(all.column_max, e.column_max);
        all.row_min = std::min(all.row_min, e.row_min);
        all.row_max = std::max(all.row_max, e.row_max);
        all.kept += e.kept;
    }
    run_shares(shares.count, [&](std::size_t s) {
        std::size_t at = 0;
        for (std::size_t before = 0; before < s; ++before) at += extents[before].kept;
        std::uint32_t* order = order_.data();
        for (std::size_t i = shares.begin(s); i < shares.end(s); ++i) {
            if (kept_slot == nullptr || kept_slot[i] != 0) order[at++] = static_cast<std::uint32_t>(i);
        }
    });
    const std::size_t kept = all.kept;
    order_.resize(kept);
    if (kept == 0) {
        cells_.clear();
        return;
    }

    // Where the bounding box of the occupied cells holds few cells per particle (a fluid, however
    // it is spread), one counting sort over that box; where the particles are sparse in a wide
    // box (two far apart), a comparison sort, so that time and memory follow the particles. The
    // box's cells are numbered in 32 bits, so a box of more goes to the comparison sort too.
    const std::size_t columns = all.column_max - all.column_min + 1, rows = all.row_max - all.row_min + 1;
    const std::size_t box_cells = columns * rows;
    // Within a cell, particles are then ordered by id: in the box, as each cell is listed (a
    // second pass over the cells was a sixth of the binning at 10^6 particles, a cell for every
    // 1.5 particles).
    if (box_cells <= 4 * kept + 4096 && box_cells <= std::numeric_limits<std::uint32_t>::max()) {
        sort_in_box(all.column_min, all.row_min, columns, rows, particles.id.data(), threading);
    } else {
        sort_sparse();
        for_shares_of(cells_.size(), threading, [&](std::size_t first_cell, std::size_t end_cell) {
            for (std::size_t c = first_cell; c < end_cell; ++c) {
                sort_cell_by_id(order_.data(), cells_[c].particles.begin, cells_[c].particles.end, particles.id.data());
            }
        });
    }
}

void CellGrid::sort_in_box(int column_min, int row_min, std::size_t columns, std::size_t rows, const std::int64_t* id,
                           const Threading& threading) {
    // Histogram, exclusive prefix sum, stable scatter: slots in (row, column, slot) order. Each
    // share of the slots counts into a histogram of its own; cell by cell, the shares' counts
    // follow each other in share order, so the scatter is the stable one of a single pass.
    const auto cell_in_box = [&](std::uint32_t slot) {
        return (row_of_[slot] - row_min) * columns + (column_of_[slot] - column_min);
    };
    const std::size_t cells = columns * rows;
    const EvenShares shares(order_.size(), threading);
    count_.resize(shares.count * cells);
    const auto histogram = [&](std::size_t s) { return count_.data() + s * cells; };
    // The histogram keeps each slot's cell for the scatter, which then reads one array, not two.
    box_cell_.resize(order_.size());
    run_shares(shares.count, [&](std::size_t s) {
        std::uint32_t* counts = histogram(s);
        std::fill(counts, counts + cells, 0u);
        std::uint32_t* box_cell = box_cell_.data();
        for (std::size_t k = shares.begin(s); k < shares.end(s); ++k) {
            const auto cell = static_cast<std::uint32_t>(cell_in_box(order_[k]));
            box_cell[k] = cell;
            ++counts[cell];
        }
    });
    // Each share's start in every cell, over shares of the box's rows on the same threads, from
    // the particles of the row shares before (a first pass, when there are several). The pass
    // counts each row share's occupied cells, which are listed the same way, below.
    const EvenShares row_shares(rows, {threading.threads, std::max<std::size_t>(threading.minimum_share / columns, 1)});
    const auto first_cell = [&](std::size_t r) { return row_shares.begin(r) * columns; };
    std::vector<std::uint32_t> row_share_start(row_shares.count, 0);
    if (row_shares.count > 1) {
        run_shares(row_shares.count - 1, [&](std::size_t r) {
            std::uint32_t total = 0;
            for (std::size_t s = 0; s < shares.count; ++s) {
                const std::uint32_t* counts = histogram(s);
                for (std::size_t c = first_cell(r); c < first_cell(r + 1); ++c) total += counts[c];
            }
            row_share_start[r + 1] = total;
        });
        for (std::size_t r = 1; r < row_shares.count; ++r) row_share_start[r] += row_share_start[r - 1];
    }
    std::vector<std::size_t> occupied(row_shares.count + 1, 0);
    run_shares(row_shares.count, [&](std::size_t r) {
        std::uint32_t start = row_share_start[r];
        std::size_t occupied_cells = 0;
        const std::size_t from = first_cell(r), to = first_cell(r + 1);
        if (shares.count == 1) {  // the loop of one share alone: a step of a small scene runs it for every cell
            std::uint32_t* counts = histogram(0);
            for (std::size_t c = from; c < to; ++c) {
                const std::uint32_t count = counts[c];
                counts[c] = start;
                start += count;
                occupied_cells += count != 0;
            }
        } else {
            for (std::size_t c = from; c < to; ++c) {
                const std::uint32_t cell_start = start;
                for (std::size_t s = 0; s < shares.count; ++s) {
                    const std::uint32_t count = histogram(s)[c];
                    histogram(s)[c] = start;
                    start += count;
                }
                occupied_cells += start != cell_start;
            }
        }
        occupied[r + 1] = occupied_cells;
    });
    for (std::size_t r = 0; r < row_shares.count; ++r) occupied[r + 1] += occupied[r];
    sorted_.resize(order_.size());
    run_shares(shares.count, [&](std::size_t s) {
        std::uint32_t* next = histogram(s);
        const std::uint32_t* box_cell = box_cell_.data();
        for (std::size_t k = shares.begin(s); k < shares.end(s); ++k) sorted_[next[box_cell[k]]++] = order_[k];
    });
    order_.swap(sorted_);
    // After the scatter, the last share's count of cell c is where cell c + 1 starts, and the box
    // gives every cell's neighbourhood directly: the cell and the one to its right, and three
    // cells in the row above.
    const std::uint32_t* const ends = histogram(shares.count - 1);
    const auto start_of = [ends](std::size_t c) { return c == 0 ? 0u : ends[c - 1]; };
    // Each row share lists its occupied cells after those of the row shares before.
    // The list keeps its size between steps, as every entry is written below: resized from empty
    // it would be set to zeros first, every step (a sixth of the binning at 102,400 particles on
    // 2 threads). With room to grow: a count that creeps up as the fluid spreads would otherwise
    // cost a fresh allocation (and its page faults) nearly every step.
    if (cells_.capacity() < occupied.back()) cells_.reserve(occupied.back() + occupied.back() / 2);
    cells_.resize(occupied.back());
    // Where a third of the box's cells or more are occupied (a fluid at a cell per particle or
    // two: 68 % at 10^6 particles), whether a cell is empty is a coin toss, and a branch on it
    // cost a fifth of the listing: there every box cell is written and only an occupied one kept
    // (the pointer moves past it). Sparser boxes (a small scene's, where few cells hold particles)
    // skip the empty cells, a branch that is then predicted; written, they cost the 651-particle
    // block drop 4 % of its run.
    const auto list_row_share = [&]<bool skip_empty>(std::size_t r) {
        // Past this share's last occupied cell, the writes of empty ones go to a cell of no use,
        // not into the next share's.
        Cell* cell = cells_.data() + occupied[r];
        Cell* const end_of_share = cells_.data() + occupied[r + 1];
        Cell unused;
        for (std::size_t box_row = row_shares.begin(r); box_row < row_shares.end(r); ++box_row) {
            const std::size_t row_start = box_row * columns;
            const bool has_row_above = box_row + 1 < rows;
            const std::size_t above_row = row_start + columns;
            // The cells at the row's ends clip their neighbourhoods to the box, and the first cell
            // of the box starts at slot 0; between them a cell's bounds are the ends of the cells
            // before its neighbours, read with no test.
            const auto list = [&]<bool inner>(std::size_t box_column, std::bool_constant<inner>) {
                const std::size_t c = row_start + box_column;
                const std::uint32_t begin = inner ? ends[c - 1] : start_of(c), end = ends[c];
                if constexpr (skip_empty) {
                    if (end == begin) return;
                }
                if (end - begin > 1) sort_cell_by_id(order_.data(), begin, end, id);
                Neighbourhood around{{begin, 0}, {end, end}};
                if constexpr (inner) {  // start_of(k) is ends[k - 1]; left and right are column - 1 and + 2
                    around.own_row.end = ends[c + 1];
                    if (has_row_above)
                        around.row_above = {ends[above_row + box_column - 2], ends[above_row + box_column + 1]};
                } else {
                    const std::size_t left = box_column > 0 ? box_column - 1 : 0;
                    const std::size_t right = box_column + 1 < columns ? box_column + 2 : columns;
                    around.own_row.end = start_of(row_start + right);
                    if (has_row_above) around.row_above = {start_of(above_row + left), start_of(above_row + right)};
                }
                *(cell < end_of_share ? cell : &unused) = {column_min + static_cast<int>(box_column),
                                                           row_min + static_cast<int>(box_row),
                                                           {begin, end},
                                                           around};
                cell += end != begin ? 1 : 0;
            };
            list(0, std::false_type{});
            for (std::size_t box_column = 1; box_column + 1 < columns; ++box_column) list(box_column, std::true_type{});
            if (columns > 1) list(columns - 1, std::false_type{});
        }
    };
    const bool dense = 3 * occupied.back() >= cells;
    run_shares(row_shares.count, [&](std::size_t r) {
        if (dense) {
            list_row_share.template operator()<false>(r);
        } else {
            list_row_share.template operator()<true>(r);
        }
    });
}

void CellGrid::sort_sparse() {
    cells_.clear();
    std::stable_sort(order_.begin(), order_.end(), [this](std::uint32_t a, std::uint32_t b) {
        return row_of_[a] < row_of_[b] || (row_of_[a] == row_of_[b] && column_of_[a] < column_of_[b]);
    });
    const auto kept = static_cast<std::uint32_t>(order_.size());
    for (std::uint32_t begin = 0; begin < kept;) {
        const std::uint32_t first = order_[begin];
        std::uint32_t end = begin + 1;
        while (end < kept && column_of_[order_[end]] == column_of_[first] && row_of_[order_[end]] == row_of_[first]) {
            ++end;
        }
        cells_.push_back({static_cast<int>(column_of_[first]), static_cast<int>(row_of_[first]), {begin, end}, {}});
        begin = end;
    }
    link_neighbourhoods();
}

void CellGrid::link_neighbourhoods() {
    // For the sparse path, with no box to look cells up in. The cells are in key order, and so is
    // the first cell the row above can contribute, (row + 1, column - 1): one cursor walks the keys
    // once. A last key larger than any cell's stops every walk without a bound check.
    const std::size_t count = cells_.size();
    keys_.resize(count + 1);
    starts_.resize(count + 1);
    for (std::size_t c = 0; c < count; ++c) {
        keys_[c] = key_of(cells_[c].column, cells_[c].row);
        starts_[c] = cells_[c].particles.begin;
    }
    keys_[count] = std::numeric_limits<std::int64_t>::max();
    starts_[count] = count == 0 ? 0 : cells_[count - 1].particles.end;
    std::size_t above = 0;
    for (std::size_t c = 0; c < count; ++c) {
        // In its own row, the cell on its right is next to it in the list, if anywhere.
        const std::size_t last = keys_[c + 1] == keys_[c] + 1 ? c + 2 : c + 1;
        const std::int64_t middle = keys_[c] + row_step;
        while (keys_[above] < middle - 1) ++above;
        std::size_t end = above;
        while (keys_[end] <= middle + 1) ++end;
        cells_[c].around = {{starts_[c], starts_[last]}, {starts_[above], starts_[end]}};
    }
}

}  // namespace sph
