#include "sph/data/cell_grid.hpp"

#include <algorithm>
#include <limits>

namespace sph {
namespace {

// A cell's key orders cells by (row, column) as one integer; key + offset moves by columns and
// key + rows_apart * row_step by rows.
constexpr std::int64_t row_step = std::int64_t{1} << 32;

std::int64_t key_of(int column, int row) {
    return row * row_step + column;
}

}  // namespace

CellGrid::CellGrid(double h, const Domain& box)
    : inverse_cell_size_(1.0 / (h * (1.0 + 1e-12))),
      origin_x_(box.x0),
      origin_y_(box.y0),
      last_column_(static_cast<int>(box.width() * inverse_cell_size_)),
      last_row_(static_cast<int>(box.height() * inverse_cell_size_)) {}

int CellGrid::coordinate(double offset, int last) const {
    const double scaled = offset * inverse_cell_size_;
    // Clamping keeps cells of particles closer than h adjacent, so particles that left the box
    // still find each other; written so that NaN lands in cell 0 instead of an undefined conversion.
    if (!(scaled >= 0.0)) return 0;
    return scaled < last ? static_cast<int>(scaled) : last;
}

void CellGrid::bin(Particles& particles, const std::vector<std::uint8_t>* keep, Carried carried) {
    sort_by_cell(particles, keep);
    particles.permute(order_, scratch_, id_scratch_, carried);
}

void CellGrid::sort_by_cell(const Particles& particles, const std::vector<std::uint8_t>* keep) {
    const std::size_t n = particles.size();
    column_of_.resize(n);
    row_of_.resize(n);
    int column_min = std::numeric_limits<int>::max(), column_max = -1;
    int row_min = column_min, row_max = -1;
    order_.resize(n);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (keep != nullptr && (*keep)[i] == 0) continue;
        const int column = column_of(particles.x[i]);
        const int row = row_of(particles.y[i]);
        column_of_[i] = static_cast<std::uint32_t>(column);
        row_of_[i] = static_cast<std::uint32_t>(row);
        column_min = std::min(column_min, column);
        column_max = std::max(column_max, column);
        row_min = std::min(row_min, row);
        row_max = std::max(row_max, row);
        order_[kept++] = static_cast<std::uint32_t>(i);
    }
    order_.resize(kept);
    cells_.clear();
    if (kept == 0) return;

    // Where the bounding box of the occupied cells holds few cells per particle (a fluid, however
    // it is spread), one counting sort over that box; where the particles are sparse in a wide
    // box (two far apart), a comparison sort, so that time and memory follow the particles.
    const std::size_t columns = column_max - column_min + 1, rows = row_max - row_min + 1;
    if (columns * rows <= 4 * kept + 4096) {
        sort_in_box(column_min, row_min, columns, rows);
    } else {
        sort_sparse();
    }

    // Within a cell, order by id. Cells hold a handful of particles, mostly already in order from
    // the previous step, so insertion sort is the cheap choice.
    const auto& id = particles.id;
    for (const Cell& cell : cells_) {
        const std::uint32_t begin = cell.particles.begin, end = cell.particles.end;
        for (std::uint32_t k = begin + 1; k < end; ++k) {
            const std::uint32_t moving = order_[k];
            std::uint32_t slot = k;
            while (slot > begin && id[order_[slot - 1]] > id[moving]) {
                order_[slot] = order_[slot - 1];
                --slot;
            }
            order_[slot] = moving;
        }
    }
}

void CellGrid::sort_in_box(int column_min, int row_min, std::size_t columns, std::size_t rows) {
    // Histogram, exclusive prefix sum, stable scatter: slots in (row, column, slot) order.
    const auto cell_in_box = [&](std::uint32_t slot) {
        return (row_of_[slot] - row_min) * columns + (column_of_[slot] - column_min);
    };
    count_.assign(columns * rows + 1, 0);
    for (const std::uint32_t slot : order_) ++count_[cell_in_box(slot) + 1];
    for (std::size_t c = 0; c < columns * rows; ++c) count_[c + 1] += count_[c];
    sorted_.resize(order_.size());
    for (const std::uint32_t slot : order_) sorted_[count_[cell_in_box(slot)]++] = slot;
    order_.swap(sorted_);
    // After the scatter, count_[c] is where cell c + 1 starts, and the box gives every cell's
    // neighbourhood directly: the cell and the one to its right, and three cells in the row above.
    const std::uint32_t* const ends = count_.data();
    const auto start_of = [ends](std::size_t c) { return c == 0 ? 0u : ends[c - 1]; };
    for (std::size_t box_row = 0; box_row < rows; ++box_row) {
        const std::size_t row_start = box_row * columns;
        for (std::size_t box_column = 0; box_column < columns; ++box_column) {
            const std::uint32_t begin = start_of(row_start + box_column), end = ends[row_start + box_column];
            if (end == begin) continue;
            const std::size_t left = box_column > 0 ? box_column - 1 : 0;
            const std::size_t right = box_column + 1 < columns ? box_column + 2 : columns;
            Neighbourhood around{{begin, start_of(row_start + right)}, {end, end}};
            if (box_row + 1 < rows) {
                const std::size_t above = row_start + columns;
                around.row_above = {start_of(above + left), start_of(above + right)};
            }
            cells_.push_back({column_min + static_cast<int>(box_column), row_min + static_cast<int>(box_row),
                              {begin, end}, around});
        }
    }
}

void CellGrid::sort_sparse() {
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
