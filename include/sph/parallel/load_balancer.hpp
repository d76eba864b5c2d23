#pragma once
// Keeps the blocks' cuts where the particles are: the layout (strips x blocks per strip) whose cuts
// are shortest across the particles' extent, cuts at the count quantiles of the particles per
// column and, in each strip, per row; moved when the busiest rank holds more than 10 % above the
// mean and better cuts exist. Every rank sees the same histograms, so every rank takes the same
// decision.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/data/cell_grid.hpp"
#include "sph/data/particles.hpp"
#include "sph/parallel/comm.hpp"
#include "sph/parallel/decomposition.hpp"

namespace sph {

/// How evenly the particles were spread over the ranks.
struct LoadBalance {
    double mean_imbalance = 1.0;  ///< average over checks of (most owned on a rank) / (mean owned)
    double last_imbalance = 1.0;
    long rebalances = 0;  ///< times the cuts moved after the start
    /// Average over checks of the halo copies' share of every rank's particles: the work spent on
    /// copies, whose densities and forces are computed but not kept.
    double halo_fraction = 0.0;
};

class LoadBalancer {
public:
    /// The busiest rank owning more than this times the mean triggers a rebalance.
    static constexpr double threshold = 1.1;
    /// Steps between looks: particles cross less than a cell per step, so a look every few steps
    /// keeps the balance while saving a reduction on the others.
    static constexpr long check_interval = 8;

    LoadBalancer(Comm& comm, int columns, int rows);

    const BlockDecomposition& blocks() const { return blocks_; }
    const LoadBalance& statistics() const { return balance_; }

    /// The first cuts, at the quantiles of the particles `owned` marks (collective). Not counted
    /// as a rebalance.
    void place(const Particles& particles, const std::vector<std::uint8_t>& owned, const CellGrid& grid);
    /// At every check_interval-th step: measures the imbalance and moves the cuts if it is too
    /// high and better cuts exist (collective). Returns whether they moved.
    bool check(long step, std::size_t owned_count, std::size_t global_count, const Particles& particles,
               const std::vector<std::uint8_t>& owned, const CellGrid& grid);

private:
    // New cuts from the particles `owned` marks; `only_if_better`: kept only when their busiest
    // block holds fewer than the present cuts' busiest, both counted where the particles are now.
    bool rebalance(const Particles& particles, const std::vector<std::uint8_t>& owned, const CellGrid& grid,
                   bool only_if_better);

    Comm& comm_;
    BlockDecomposition blocks_;
    LoadBalance balance_;
    double imbalance_sum_ = 0.0, halo_sum_ = 0.0;
    long checks_ = 0;
};

}  // namespace sph
