#pragma once
// Linked cells of size h anchored at the domain origin, rebuilt every step by counting sort.
// After `bin`, the particle arrays are ordered by (cell row, cell column, id), so the particles of
// one row of three neighbouring cells form one contiguous range. Every neighbour sum then runs in
// the same order (cells in order, particles of a cell by id) on any number of ranks.

#include <array>
#include <cstdint>
#include <vector>

#include "sph/particles.hpp"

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
    /// `h`: kernel support [m]; `extent`: side of the square domain [m], anchored at the origin.
    /// Cells are a hair wider than h so that rounding in x / h can never put two particles closer
    /// than h into cells that are not neighbours.
    explicit CellGrid(double h, double extent = 1.0);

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
    /// Cell columns (and rows) of the whole domain.
    int domain_columns() const { return last_coordinate_ + 1; }

    /// Global cell coordinate of a position [m], clamped to the domain's cells.
    int cell_coordinate(double position) const;

private:
    double inverse_cell_size_;
    int last_coordinate_;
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
