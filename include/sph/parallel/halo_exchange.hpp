#pragma once
// What crosses between ranks in a step, and which slots of a rank's particle store it owns. A step
// starts with one exchange: every owned particle goes to the owner of its cell and a copy to
// every rank that owns a cell next to it. Once the store is binned, a plan lists per neighbour
// rank the slots whose values go out and come in, in the same global (cell, id) order on both
// sides, so that a field (the densities) crosses with no ids. On one rank all of it is a no-op.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/data/cell_grid.hpp"
#include "sph/data/particles.hpp"
#include "sph/parallel/comm.hpp"
#include "sph/parallel/decomposition.hpp"

namespace sph {

/// A field of the particles' state that crosses between ranks with them.
using CarriedField = std::vector<double> Particles::*;

/// What this rank sent in the exchanges of particles and fields.
struct ExchangeTraffic {
    long exchanges = 0;
    long all_rank_exchanges = 0;           ///< those that had to reach beyond the neighbours
    std::int64_t messages = 0;             ///< in the exchanges with the neighbours alone, empty ones too
    std::int64_t bytes = 0;                ///< their payload
    std::int64_t all_rank_bytes = 0;       ///< the payload of the exchanges with every rank
};

class HaloExchange {
public:
    /// `carry_accelerations`: the particles' accelerations cross with them (the second-order
    /// scheme's prediction needs last step's; otherwise they would be 40 % more bytes for nothing).
    /// `carry_density_offset`: so does Particles::rho_offset (continuity density).
    HaloExchange(Comm& comm, bool carry_accelerations, bool carry_density_offset = false);

    /// Every slot of a store of `slots` particles is owned: before the first exchange, or after
    /// a state of owned particles was put back. Such owners are arbitrary: the next exchange
    /// reaches every rank.
    void own_all(std::size_t slots);
    /// The slots where `gone` is 1 were removed from the store (which was compacted, keeping the
    /// order of the others): their flags go too.
    void drop(const std::vector<std::uint8_t>& gone);

    /// Migration and halo copies in one exchange (collective): each owned particle goes to the
    /// rank that owns its cell now, a copy to every rank that needs that cell as halo. What
    /// arrives is appended to `particles`; kept_slots() then tells binning what stays. The
    /// messages go to the blocks around this one alone unless `reach_every_rank` (which every
    /// rank must give alike: the cuts moved, or leaves_neighbourhood() held on some rank) or the
    /// owners were set by own_all().
    void exchange_particles(Particles& particles, const BlockDecomposition& blocks, const CellGrid& grid,
                            bool reach_every_rank);
    /// The slots binning keeps (the others left or were last step's halo copies); null on one rank.
    const std::vector<std::uint8_t>* kept_slots() const { return comm_.size() == 1 ? nullptr : &keep_; }

    /// After binning: which slots are owned, and the plan of the field exchange.
    void plan(std::size_t slots, const CellGrid& grid, const BlockDecomposition& blocks);
    /// Whether some owned particle of this rank, all of which lie in `owned`, is where the next
    /// exchange, with the cuts of the last plan(), could not deliver it or its halo copies
    /// through the neighbours alone: beyond one cell around the rank's block. Local: the
    /// end-of-step survey or-s it over the ranks in its own reduction.
    bool leaves_neighbourhood(const ParticleExtent& owned, const CellGrid& grid) const;
    /// Halo copies receive their owners' values of `field`: one message each way per neighbour.
    void exchange_field(std::vector<double>& field);
    /// The same for items that lie in cells but are not particles (walls of dummy particles):
    /// item k in cell cells[k] has `width` values from values[width k] on, complete on the rank
    /// that owns its cell, which sends them to the ranks that have the cell as halo. Collective.
    void exchange_cell_values(const BlockDecomposition& blocks, const std::vector<std::array<int, 2>>& cells,
                              std::vector<double>& values, std::size_t width);

    bool owned(std::size_t slot) const { return owned_[slot] != 0; }
    /// Per slot, 1 where owned.
    const std::vector<std::uint8_t>& owned_slots() const { return owned_; }
    std::size_t owned_count() const { return owned_count_; }
    /// The slots whose particles count in sums over the run (walls' tally): null on one rank, all.
    const std::vector<std::uint8_t>* counted_slots() const { return comm_.size() == 1 ? nullptr : &owned_; }

    /// Every rank's owned particles, `global_count` of them with ids below `id_range`, in id
    /// order, on rank 0; empty on the others; the carried fields only `with_state` (zero
    /// otherwise). Collective.
    Particles gather(const Particles& particles, std::size_t global_count, std::size_t id_range,
                     bool with_state = false) const;

    const ExchangeTraffic& traffic() const { return traffic_; }

private:
    void count_sent(const std::vector<Bytes>& messages, bool to_all_ranks);

    Comm& comm_;
    std::vector<CarriedField> carried_;  // the state's fields that cross besides motion and id
    std::vector<std::uint8_t> owned_, keep_;
    std::size_t owned_count_ = 0;
    // The field exchange's partners: the blocks around this one when the store was binned.
    std::vector<int> neighbours_;
    // The cells whose particles and halo copies the neighbours alone can take (empty for an empty
    // block), and whether own_all() made owners the cuts did not choose.
    CellBlock reach_;
    bool arbitrary_owners_ = true;
    std::vector<std::vector<std::uint32_t>> send_slots_, recv_slots_;  // per neighbour
    ExchangeTraffic traffic_;
};

}  // namespace sph
