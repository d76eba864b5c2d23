#include "sph/data/cell_grid.hpp"

#include <algorithm>
#include <limits>

namespace sph {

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

void CellGrid::bin(Particles& particles, const std::vector<std::uint8_t>* keep) {
    const std::size_t n = particles.size();
    const auto kept = [keep](std::size_t i) { return keep == nullptr || (*keep)[i] != 0; };
    std::size_t kept_count = n;
    if (keep != nullptr) kept_count = static_cast<std::size_t>(std::count(keep->begin(), keep->begin() + n, 1));
    if (kept_count == 0) {
        particles.permute({}, scratch_, id_scratch_);
        order_.clear();
        columns_ = rows_ = 0;
        cell_start_.assign(1, 0);
        return;
    }
    int column_min = std::numeric_limits<int>::max(), column_max = std::numeric_limits<int>::min();
    int row_min = column_min, row_max = column_max;
    cell_of_.resize(n);
    row_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!kept(i)) continue;
        const int column = column_of(particles.x[i]);
        const int row = row_of(particles.y[i]);
        cell_of_[i] = static_cast<std::uint32_t>(column);
        row_of_[i] = static_cast<std::uint32_t>(row);
        column_min = std::min(column_min, column);
        column_max = std::max(column_max, column);
        row_min = std::min(row_min, row);
        row_max = std::max(row_max, row);
    }
    column0_ = column_min;
    row0_ = row_min;
    columns_ = column_max - column_min + 1;
    rows_ = row_max - row_min + 1;
    const std::size_t cells = static_cast<std::size_t>(columns_) * rows_;
    for (std::size_t i = 0; i < n; ++i) {
        if (!kept(i)) continue;
        const std::size_t column = cell_of_[i] - column0_;
        const std::size_t row = row_of_[i] - row0_;
        cell_of_[i] = static_cast<std::uint32_t>(row * columns_ + column);
    }

    // Counting sort: histogram, exclusive prefix sum, stable scatter.
    cell_start_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (kept(i)) ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    order_.resize(kept_count);
    {
        std::vector<std::uint32_t>& next = scratch_cursor_;
        next.assign(cell_start_.begin(), cell_start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) {
            if (kept(i)) order_[next[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
        }
    }
    // Within a cell, order by id. Cells hold a handful of particles, mostly already in order from
    // the previous step, so insertion sort is the cheap choice.
    const auto& id = particles.id;
    for (std::size_t c = 0; c < cells; ++c) {
        const std::uint32_t begin = cell_start_[c], end = cell_start_[c + 1];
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
    particles.permute(order_, scratch_, id_scratch_);
}

}  // namespace sph
