#pragma once
// Linked cells of size h anchored at the domain's corner (x0, y0), rebuilt every step by counting sort.
// After `bin`, the particle arrays are ordered by (cell row, cell column, id), so the particles of
// one row of three neighbouring cells form one contiguous range. Every neighbour sum then runs in
// the same order (cells in order, particles of a cell by id) on any number of ranks.

#include <array>
#include <cstdint>
#include <vector>

#include "sph/data/domain.hpp"
#include "sph/data/particles.hpp"

namespace sph {

/// A contiguous range [begin, end) of particle positions.
struct IndexRange {
    std::uint32_t begin, end;
};

/// The candidates of every particle of one cell: the rows of three cells below, level with and
/// above it, in cell order, clipped to the grid.
struct Neighbourhood {
    std::array<IndexRange, 3> rows;
    int count = 0;
};

class CellGrid {
public:
    /// `h`: kernel support [m]; `box`: the domain, whose corner (x0, y0) anchors the cells.
    /// Cells are a hair wider than h so that rounding in x / h can never put two particles closer
    /// than h into cells that are not neighbours.
    explicit CellGrid(double h, const Domain& box = {});

    /// Sorts `particles` into cell order and records where each cell starts. Only the bounding box
    /// of occupied cells is stored, so a fluid resting in a corner costs cells only where it is.
    /// With `keep`, particles whose entry is 0 are dropped in the same pass.
    void bin(Particles& particles, const std::vector<std::uint8_t>* keep = nullptr);

    int columns() const { return columns_; }
    int rows() const { return rows_; }
    /// Particles of cell (column, row), both counted within the bounding box.
    IndexRange cell(int column, int row) const {
        const auto c = static_cast<std::size_t>(row) * columns_ + column;
        return {cell_start_[c], cell_start_[c + 1]};
    }
    /// Particles of the cells (column - 1 .. column + 1, row), clipped to the grid.
    IndexRange row_neighbours(int column, int row) const {
        const auto base = static_cast<std::size_t>(row) * columns_;
        const int first = column > 0 ? column - 1 : 0;
        const int last = column + 1 < columns_ ? column + 1 : columns_ - 1;
        return {cell_start_[base + first], cell_start_[base + last + 1]};
    }

    Neighbourhood neighbourhood(int column, int row) const {
        Neighbourhood around;
        for (int r = row - 1; r <= row + 1; ++r) {
            if (r >= 0 && r < rows_) around.rows[around.count++] = row_neighbours(column, r);
        }
        return around;
    }

    /// Global column of the grid's column 0.
    int first_column() const { return column0_; }
    /// Cell columns and rows of the whole domain.
    int domain_columns() const { return last_column_ + 1; }
    int domain_rows() const { return last_row_ + 1; }

    /// Global cell column of x [m] (row of y), clamped to the domain's cells.
    int column_of(double x) const { return coordinate(x - origin_x_, last_column_); }
    int row_of(double y) const { return coordinate(y - origin_y_, last_row_); }

private:
    int coordinate(double offset, int last) const;

    double inverse_cell_size_;
    double origin_x_, origin_y_;
    int last_column_, last_row_;
    int column0_ = 0, row0_ = 0;  // global coordinates of the bounding box's first cell
    int columns_ = 0, rows_ = 0;
    std::vector<std::uint32_t> cell_start_;  // size columns * rows + 1
    std::vector<std::uint32_t> cell_of_;     // per particle, before sorting: column, then cell index
    std::vector<std::uint32_t> row_of_;
    std::vector<std::uint32_t> order_;
    std::vector<std::uint32_t> scratch_cursor_;
    std::vector<double> scratch_;
    std::vector<std::int64_t> id_scratch_;
};

}  // namespace sph
