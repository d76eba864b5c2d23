#include "sph/parallel/load_balancer.hpp"

#include <cmath>

namespace sph {

LoadBalancer::LoadBalancer(Comm& comm, int columns) : comm_(comm), strips_(comm.size(), columns) {}

void LoadBalancer::place(const Particles& particles, const std::vector<std::uint8_t>& owned, const CellGrid& grid) {
    rebalance(particles, owned, grid);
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
    if (balance_.last_imbalance > threshold && most > ideal && rebalance(particles, owned, grid)) {
        ++balance_.rebalances;
        return true;
    }
    return false;
}

bool LoadBalancer::rebalance(const Particles& particles, const std::vector<std::uint8_t>& owned,
                             const CellGrid& grid) {
    std::vector<std::int64_t> per_column(strips_.columns(), 0);
    for (std::size_t k = 0; k < particles.size(); ++k) {
        if (owned[k]) ++per_column[grid.column_of(particles.x[k])];
    }
    comm_.sum_all(per_column);
    auto cuts = StripDecomposition::balanced_cuts(per_column, comm_.size());
    if (StripDecomposition::busiest(per_column, cuts) >= StripDecomposition::busiest(per_column, strips_.cuts())) {
        return false;
    }
    strips_.set_cuts(std::move(cuts));
    return true;
}

}  // namespace sph
