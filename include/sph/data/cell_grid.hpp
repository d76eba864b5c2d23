#pragma once
// Linked cells of size h anchored at the domain's corner (x0, y0), rebuilt every step.
// After `bin`, the particle arrays are ordered by (cell row, cell column, id), so the particles of
// one row of neighbouring cells form one contiguous range. Every neighbour sum then runs in
// the same order (cells in order, particles of a cell by id) on any number of ranks.
//
// Only occupied cells are stored, each with the ranges of its candidates, so memory follows the
// particles: two particles at opposite corners of a box of 1e10 cells cost two cells, not 40 GB.

#include <cstdint>
#include <vector>

#include "sph/data/domain.hpp"
#include "sph/data/particles.hpp"

namespace sph {

/// A contiguous range [begin, end) of particle positions.
struct IndexRange {
    std::uint32_t begin, end;
};

/// The candidates ahead of the particles of one cell in slot order, in cell order, clipped to the
/// domain: its own row from the cell itself to the cell on its right, and the row above, three cells
/// wide. A pair loop that visits each pair once, from its particle earlier in slot order, needs no
/// more: the cells below and to the left hold only particles before it.
struct Neighbourhood {
    IndexRange own_row;    ///< the cell itself and the cell on its right
    IndexRange row_above;  ///< the three cells above; empty when none of them is occupied
};

/// One occupied cell, at global cell coordinates (column, row).
struct Cell {
    int column, row;
    IndexRange particles;
    Neighbourhood around;
};

class CellGrid {
public:
    /// `h`: kernel support [m]; `box`: the domain, whose corner (x0, y0) anchors the cells.
    /// Cells are a hair wider than h so that rounding in x / h can never put two particles closer
    /// than h into cells that are not neighbours.
    explicit CellGrid(double h, const Domain& box = {});

    /// Sorts `particles` into cell order and lists the occupied cells with their neighbourhoods.
    /// With `keep`, particles whose entry is 0 are dropped in the same pass; `carried` says which
    /// derived fields follow their particles; `threading` may share the reordering of the fields.
    /// With `before`, the fields are reordered into its arrays (Particles::permute_keeping), which
    /// are left holding the particles as they came, every slot, in their old order.
    void bin(Particles& particles, const std::vector<std::uint8_t>* keep = nullptr, Carried carried = {},
             const Threading& threading = {}, Particles* before = nullptr);

    /// The occupied cells, in (row, column) order.
    const std::vector<Cell>& cells() const { return cells_; }

    /// Cell columns and rows of the whole domain.
    int domain_columns() const { return last_column_ + 1; }
    int domain_rows() const { return last_row_ + 1; }

    /// Global cell column of x [m] (row of y), clamped to the domain's cells.
    int column_of(double x) const { return coordinate(x - origin_x_, inverse_cell_size_, last_column_); }
    int row_of(double y) const { return coordinate(y - origin_y_, inverse_cell_size_, last_row_); }

private:
    // Clamping keeps cells of particles closer than h adjacent, so particles that left the box
    // still find each other; NaN lands in cell 0 (0 < NaN is false), never in an undefined
    // conversion. A max and a min, written so that they compile to maxpd and minpd: the binning
    // takes particles two at a time.
    static int coordinate(double offset, double inverse_cell_size, int last) {
        const double scaled = offset * inverse_cell_size;
        const double not_below = 0.0 < scaled ? scaled : 0.0;
        const double within = not_below < last ? not_below : last;
        return static_cast<int>(within);
    }
    void sort_by_cell(const Particles& particles, const std::vector<std::uint8_t>* keep, const Threading& threading);
    void sort_in_box(int column_min, int row_min, std::size_t columns, std::size_t rows, const std::int64_t* id,
                     const Threading& threading);
    void sort_sparse();
    void link_neighbourhoods();

    double inverse_cell_size_;
    double origin_x_, origin_y_;
    int last_column_, last_row_;
    std::vector<Cell> cells_;
    std::vector<std::uint32_t> column_of_, row_of_;  // per particle, before sorting
    std::vector<std::uint32_t> order_, sorted_;      // the kept slots, in cell order after sorting
    std::vector<std::uint32_t> count_;               // histograms of the counting sort, one per share
    std::vector<std::uint32_t> box_cell_;            // per kept slot in order_, its cell in the box
    std::vector<std::int64_t> keys_;                 // per cell, and one past the last
    std::vector<std::uint32_t> starts_;              // per cell, and the end of the last
    std::vector<double> scratch_;
    std::vector<std::int64_t> id_scratch_;
};

}  // namespace sph
