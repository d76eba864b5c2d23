#pragma once
// What crosses between ranks in a step, and which slots of a rank's particle store it owns. A step
// starts with one exchange: every owned particle goes to the owner of its column and a copy to
// every rank that owns a column next to it. Once the store is binned, a plan lists per neighbour
// rank the slots whose values go out and come in, in the same global (cell, id) order on both
// sides, so that a field (the densities) crosses with no ids. On one rank all of it is a no-op.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/data/cell_grid.hpp"
#include "sph/data/particles.hpp"
#include "sph/parallel/comm.hpp"
#include "sph/parallel/decomposition.hpp"

namespace sph {

class HaloExchange {
public:
    /// `carry_accelerations`: the particles' accelerations cross with them (the second-order
    /// scheme's prediction needs last step's; otherwise they would be 40 % more bytes for nothing).
    HaloExchange(Comm& comm, bool carry_accelerations);

    /// Every slot of a store of `slots` particles is owned: before the first exchange, or after
    /// a state of owned particles was put back.
    void own_all(std::size_t slots);
    /// The slots where `gone` is 1 were removed from the store (which was compacted, keeping the
    /// order of the others): their flags go too.
    void drop(const std::vector<std::uint8_t>& gone);

    /// Migration and halo copies in one exchange (collective): each owned particle goes to the
    /// rank that owns its column now, a copy to every rank that needs that column as halo. What
    /// arrives is appended to `particles`; kept_slots() then tells binning what stays.
    void exchange_particles(Particles& particles, const StripDecomposition& strips, const CellGrid& grid);
    /// The slots binning keeps (the others left or were last step's halo copies); null on one rank.
    const std::vector<std::uint8_t>* kept_slots() const { return comm_.size() == 1 ? nullptr : &keep_; }

    /// After binning: which slots are owned, and the plan of the field exchange.
    void plan(std::size_t slots, const CellGrid& grid, const StripDecomposition& strips);
    /// Halo copies receive their owners' values of `field` (collective).
    void exchange_field(std::vector<double>& field);

    bool owned(std::size_t slot) const { return owned_[slot] != 0; }
    /// Per slot, 1 where owned.
    const std::vector<std::uint8_t>& owned_slots() const { return owned_; }
    std::size_t owned_count() const { return owned_count_; }
    /// The slots whose particles count in sums over the run (walls' tally): null on one rank, all.
    const std::vector<std::uint8_t>* counted_slots() const { return comm_.size() == 1 ? nullptr : &owned_; }

    /// Every rank's owned particles, `global_count` of them with ids below `id_range`, in id
    /// order, on rank 0; empty on the others; accelerations only `with_accelerations` (zero
    /// otherwise). Collective.
    Particles gather(const Particles& particles, std::size_t global_count, std::size_t id_range,
                     bool with_accelerations = false) const;

private:
    template <typename Record>
    Particles gather_as(const Particles& particles, std::size_t global_count, std::size_t id_range) const;
    template <typename Record>
    void exchange_as(Particles& particles, const StripDecomposition& strips, const CellGrid& grid);

    Comm& comm_;
    bool carry_accelerations_;
    std::vector<std::uint8_t> owned_, keep_;
    std::size_t owned_count_ = 0;
    std::vector<std::vector<std::uint32_t>> send_slots_, recv_slots_;
};

}  // namespace sph
