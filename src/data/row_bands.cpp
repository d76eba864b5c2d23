#include "sph/data/row_bands.hpp"

#include <algorithm>

namespace sph {

void RowBands::split(const CellGrid& grid) {
    const std::vector<Cell>& cells = grid.cells();
    const auto cell_count = static_cast<std::uint32_t>(cells.size());
    const std::uint32_t particles = cells.empty() ? 0 : cells.back().particles.end;
    const std::size_t wanted = shares_for(particles, threading_);
    if (bands_.size() < wanted) bands_.resize(wanted);

    // Cuts at the first row that starts at or past each share of the particles.
    cuts_.assign(1, 0);
    for (std::uint32_t c = 1; c < cell_count && cuts_.size() < wanted; ++c) {
        if (cells[c].row == cells[c - 1].row) continue;
        const std::uint64_t share = static_cast<std::uint64_t>(particles) * cuts_.size() / wanted;
        if (cells[c].particles.begin >= share) cuts_.push_back(c);
    }
    cuts_.push_back(cell_count);

    count_ = cuts_.size() - 1;
    for (std::size_t b = 0; b < count_; ++b) {
        RowBand& band = bands_[b];
        band.first_cell = cuts_[b];
        band.end_cell = cuts_[b + 1];
        if (band.first_cell == band.end_cell) {  // no cells at all
            band.last_row_cell = band.first_cell;
            band.slots = {0, 0};
            band.last_row_slot = 0;
            continue;
        }
        // Back from its end, over its last row only.
        const int last_row = cells[band.end_cell - 1].row;
        band.last_row_cell = band.end_cell - 1;
        while (band.last_row_cell > band.first_cell && cells[band.last_row_cell - 1].row == last_row)
            --band.last_row_cell;
        band.slots = {cells[band.first_cell].particles.begin, cells[band.end_cell - 1].particles.end};
        band.last_row_slot = cells[band.last_row_cell].particles.begin;
    }
}

void RowBands::for_each(const std::function<void(std::size_t)>& body) const {
    run_shares(count_, body);
}

}  // namespace sph
