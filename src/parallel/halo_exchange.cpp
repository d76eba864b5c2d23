#include "sph/parallel/halo_exchange.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>

#include "sph/parallel/records.hpp"

namespace sph {
namespace {

// What crosses between ranks for a particle that moves or is copied as halo; the state fields
// the run carries (HaloExchange's constructor) follow it, one double each.
struct MovingParticle {
    double x, y, vx, vy;
    std::int64_t id;
};

// What rank 0 gathers for observers that need the whole set; a whole state has the carried fields after it.
struct GatheredParticle {
    double x, y, vx, vy, rho, p;
    std::int64_t id;
};

// Records of a fixed part and `extras` doubles from the fields `extras` names, packed with no padding.
template <typename Fixed>
void append_with_extras(Bytes& bytes, const Fixed& fixed, const Particles& p, std::size_t i,
                        const std::vector<CarriedField>& extras) {
    append_record(bytes, fixed);
    for (const CarriedField field : extras) append_record(bytes, (p.*field)[i]);
}

// Calls take(fixed, values) for every record of `bytes`, values pointing at its extras.
template <typename Fixed, typename Take>
void for_each_with_extras(const Bytes& bytes, std::size_t extras, const Take& take) {
    const std::size_t stride = sizeof(Fixed) + extras * sizeof(double);
    std::vector<double> values(extras);
    for (std::size_t at = 0; at + stride <= bytes.size(); at += stride) {
        Fixed fixed;
        std::memcpy(&fixed, bytes.data() + at, sizeof fixed);
        if (extras > 0) std::memcpy(values.data(), bytes.data() + at + sizeof fixed, extras * sizeof(double));
        take(fixed, values.data());
    }
}

// Writes a record's motion, id (and density and pressure, when it has them) and carried fields into slot k.
template <typename Record>
void place_record(Particles& p, std::size_t k, const Record& r, const std::vector<CarriedField>& fields,
                  const double* values) {
    p.x[k] = r.x;
    p.y[k] = r.y;
    p.vx[k] = r.vx;
    p.vy[k] = r.vy;
    p.id[k] = r.id;
    if constexpr (requires { r.rho; }) {
        p.rho[k] = r.rho;
        p.p[k] = r.p;
    }
    for (std::size_t e = 0; e < fields.size(); ++e) (p.*fields[e])[k] = values[e];
}

}  // namespace

HaloExchange::HaloExchange(Comm& comm, bool carry_accelerations, bool carry_density_offset) : comm_(comm) {
    if (carry_accelerations) carried_ = {&Particles::ax, &Particles::ay};
    if (carry_density_offset) carried_.push_back(&Particles::rho_offset);
}

void HaloExchange::own_all(std::size_t slots) {
    owned_.assign(slots, 1);
    owned_count_ = slots;
    arbitrary_owners_ = true;
}

void HaloExchange::drop(const std::vector<std::uint8_t>& gone) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < owned_.size(); ++k) {
        if (!gone[k]) owned_[kept++] = owned_[k];
    }
    owned_.resize(kept);
    owned_count_ = static_cast<std::size_t>(std::count(owned_.begin(), owned_.end(), std::uint8_t{1}));
}

void HaloExchange::exchange_particles(Particles& particles, const BlockDecomposition& blocks, const CellGrid& grid,
                                      bool reach_every_rank) {
    if (comm_.size() == 1) return;
    const bool every_rank = reach_every_rank || arbitrary_owners_;
    // Receivers tell owned from halo by the cell, with the same cuts as everyone.
    const int self = comm_.rank();
    const std::vector<int>& neighbours = blocks.neighbours(self);
    std::vector<Bytes> to_neighbour(neighbours.size());
    // Ranks beyond the neighbours: after the cuts moved or a state was shared out anew, or a
    // particle that crossed a whole block in one step.
    std::map<int, Bytes> to_far_rank;
    const auto send = [&](int rank, const MovingParticle& motion, std::size_t k) {
        const auto near = std::find(neighbours.begin(), neighbours.end(), rank);
        append_with_extras(near != neighbours.end() ? to_neighbour[near - neighbours.begin()] : to_far_rank[rank],
                           motion, particles, k, carried_);
    };
    keep_.assign(particles.size(), 0);
    // Cells strictly inside this rank's block: their particles stay and nobody needs them.
    const CellBlock& own = blocks.block(self);
    const CellBlock inner{own.column_begin + 1, own.column_end - 1, own.row_begin + 1, own.row_end - 1};
    for (std::size_t k = 0; k < particles.size(); ++k) {
        if (!owned_[k]) continue;  // last step's halo copy: its owner sends a fresh one
        const int column = grid.column_of(particles.x[k]), row = grid.row_of(particles.y[k]);
        if (inner.contains(column, row)) {
            keep_[k] = 1;
            continue;
        }
        const int owner = blocks.owner(column, row);
        const MovingParticle motion{particles.x[k], particles.y[k], particles.vx[k], particles.vy[k], particles.id[k]};
        if (owner == self) {
            keep_[k] = 1;
        } else {
            send(owner, motion, k);
        }
        for (const int r : blocks.halo_ranks(column, row)) {
            if (r == self) {
                keep_[k] = 1;  // leaving, but this rank still needs it as halo
            } else {
                send(r, motion, k);
            }
        }
    }
    // A step's usual traffic goes to the blocks around each one; every rank exchanges with
    // every other only when all know that some must (the survey at the end of the last step
    // or-ed leaves_neighbourhood() over the ranks), so that no reduction is spent here.
    std::vector<Bytes> incoming;
    if (every_rank) {
        std::vector<Bytes> to_rank(comm_.size());
        for (std::size_t n = 0; n < neighbours.size(); ++n) to_rank[neighbours[n]] = std::move(to_neighbour[n]);
        for (auto& [rank, bytes] : to_far_rank) to_rank[rank] = std::move(bytes);
        count_sent(to_rank, true);
        incoming = comm_.exchange(to_rank);
    } else {
        if (!to_far_rank.empty()) {
            throw std::logic_error("rank " + std::to_string(self) + " has particles for rank " +
                                   std::to_string(to_far_rank.begin()->first) +
                                   ", beyond its neighbours, in an exchange with its neighbours only");
        }
        count_sent(to_neighbour, false);
        incoming = comm_.exchange_with_neighbours(neighbours, to_neighbour);
    }
    // Fields not carried are sized; the stages that compute them come before any use.
    for (const Bytes& from : incoming) {
        for_each_with_extras<MovingParticle>(from, carried_.size(), [&](const MovingParticle& m, const double* extra) {
            particles.resize(particles.size() + 1);
            place_record(particles, particles.size() - 1, m, carried_, extra);
            keep_.push_back(1);
        });
    }
}

void HaloExchange::count_sent(const std::vector<Bytes>& messages, bool to_all_ranks) {
    ++traffic_.exchanges;
    std::int64_t bytes = 0;
    for (const Bytes& message : messages) bytes += static_cast<std::int64_t>(message.size());
    if (to_all_ranks) {
        ++traffic_.all_rank_exchanges;
        traffic_.all_rank_bytes += bytes;
    } else {
        traffic_.messages += static_cast<std::int64_t>(messages.size());
        traffic_.bytes += bytes;
    }
}

void HaloExchange::plan(std::size_t slots, const CellGrid& grid, const BlockDecomposition& blocks) {
    owned_.assign(slots, 1);
    owned_count_ = slots;
    arbitrary_owners_ = false;
    if (comm_.size() == 1) return;
    const int self = comm_.rank();
    neighbours_ = blocks.neighbours(self);
    // A particle binned in this rank's block can be taken by the neighbours alone while it stays
    // within one cell of the block (decomposition.hpp).
    const CellBlock& own = blocks.block(self);
    reach_ = own.empty() ? CellBlock{} : CellBlock{own.column_begin - 1, own.column_end + 1, own.row_begin - 1,
                                                   own.row_end + 1};
    send_slots_.assign(neighbours_.size(), {});
    recv_slots_.assign(neighbours_.size(), {});
    const auto neighbour_index = [&](int rank) {
        const auto at = std::find(neighbours_.begin(), neighbours_.end(), rank);
        if (at == neighbours_.end()) {
            throw std::logic_error("rank " + std::to_string(rank) + " shares halo cells with rank " +
                                   std::to_string(self) + " but is not among its neighbours");
        }
        return static_cast<std::size_t>(at - neighbours_.begin());
    };
    // Both sides walk the same global (cell, id) order, so the k-th value a rank sends to a
    // neighbour is the k-th halo slot that neighbour fills with values from it.
    // The cells are in (row, column) order: slots come out in ascending (cell, id) order.
    for (const Cell& cell : grid.cells()) {
        const int owner = blocks.owner(cell.column, cell.row);
        const IndexRange slots = cell.particles;
        if (owner == self) {
            for (const int r : blocks.halo_ranks(cell.column, cell.row)) {
                auto& to = send_slots_[neighbour_index(r)];
                for (std::uint32_t k = slots.begin; k < slots.end; ++k) to.push_back(k);
            }
        } else {
            auto& from = recv_slots_[neighbour_index(owner)];
            for (std::uint32_t k = slots.begin; k < slots.end; ++k) from.push_back(k);
            std::fill(owned_.begin() + slots.begin, owned_.begin() + slots.end, 0);
            owned_count_ -= slots.end - slots.begin;
        }
    }
}

bool HaloExchange::leaves_neighbourhood(const ParticleExtent& owned, const CellGrid& grid) const {
    if (comm_.size() == 1 || !(owned.lowest_x <= owned.highest_x)) return false;  // one rank, or none owned
    // Cells grow with x and y, so the extremes decide for every particle between them.
    return reach_.empty() || !reach_.contains(grid.column_of(owned.lowest_x), grid.row_of(owned.lowest_y)) ||
           !reach_.contains(grid.column_of(owned.highest_x), grid.row_of(owned.highest_y));
}

void HaloExchange::exchange_field(std::vector<double>& field) {
    if (comm_.size() == 1) return;
    std::vector<Bytes> outgoing(neighbours_.size());
    for (std::size_t n = 0; n < neighbours_.size(); ++n) {
        for (const std::uint32_t k : send_slots_[n]) append_record(outgoing[n], field[k]);
    }
    count_sent(outgoing, false);
    const auto received = comm_.exchange_with_neighbours(neighbours_, outgoing);
    for (std::size_t n = 0; n < neighbours_.size(); ++n) {
        const auto values = records_of<double>(received[n]);
        if (values.size() != recv_slots_[n].size()) {
            throw std::logic_error("halo values from rank " + std::to_string(neighbours_[n]) +
                                   " do not match its halo");
        }
        for (std::size_t v = 0; v < values.size(); ++v) field[recv_slots_[n][v]] = values[v];
    }
}

void HaloExchange::exchange_cell_values(const BlockDecomposition& blocks, const std::vector<std::array<int, 2>>& cells,
                                        std::vector<double>& values, std::size_t width) {
    if (comm_.size() == 1) return;
    const int self = comm_.rank();
    const std::vector<int>& neighbours = blocks.neighbours(self);
    const auto index_of = [&](int rank) {
        return static_cast<std::size_t>(std::find(neighbours.begin(), neighbours.end(), rank) - neighbours.begin());
    };
    // Both sides walk the items in index order: the k-th values a rank gets from a neighbour are
    // those of the k-th item it expects from it.
    std::vector<Bytes> outgoing(neighbours.size());
    std::vector<std::vector<std::size_t>> expected(neighbours.size());
    for (std::size_t k = 0; k < cells.size(); ++k) {
        const auto [column, row] = cells[k];
        const int owner = blocks.owner(column, row);
        const RankSet needing = blocks.halo_ranks(column, row);
        if (owner == self) {
            for (const int r : needing) {
                for (std::size_t v = 0; v < width; ++v) append_record(outgoing[index_of(r)], values[width * k + v]);
            }
        } else if (std::find(needing.begin(), needing.end(), self) != needing.end()) {
            expected[index_of(owner)].push_back(k);
        }
    }
    count_sent(outgoing, false);
    const auto received = comm_.exchange_with_neighbours(neighbours, outgoing);
    for (std::size_t n = 0; n < neighbours.size(); ++n) {
        const auto incoming = records_of<double>(received[n]);
        if (incoming.size() != width * expected[n].size()) {
            throw std::logic_error("values of cells from rank " + std::to_string(neighbours[n]) + " do not match its cells");
        }
        for (std::size_t e = 0; e < expected[n].size(); ++e) {
            std::copy_n(incoming.begin() + static_cast<std::ptrdiff_t>(width * e), width,
                        values.begin() + static_cast<std::ptrdiff_t>(width * expected[n][e]));
        }
    }
}

// Placed by id into `id_range` slots, then closed up over the ids that are gone (particles a
// run excluded): id order in one pass, with no sort.
Particles HaloExchange::gather(const Particles& particles, std::size_t global_count, std::size_t id_range,
                               bool with_state) const {
    const std::vector<CarriedField> none;
    const std::vector<CarriedField>& extras = with_state ? carried_ : none;
    Particles gathered;
    std::vector<std::uint8_t> present;
    std::size_t count = 0;
    const auto place = [&](const GatheredParticle& g, const double* extra) {
        const auto slot = static_cast<std::size_t>(g.id);
        place_record(gathered, slot, g, extras, extra);
        present[slot] = 1;
        ++count;
    };
    const auto start = [&] {
        gathered.resize(id_range);
        present.assign(id_range, 0);
    };
    const auto record = [&particles](std::size_t i) {
        return GatheredParticle{particles.x[i],   particles.y[i], particles.vx[i], particles.vy[i],
                                particles.rho[i], particles.p[i], particles.id[i]};
    };
    if (comm_.size() == 1) {  // no bytes to pack for a rank that gathers from itself
        start();
        std::vector<double> extra(extras.size());
        for (std::size_t i = 0; i < particles.size(); ++i) {
            for (std::size_t e = 0; e < extras.size(); ++e) extra[e] = (particles.*extras[e])[i];
            place(record(i), extra.data());
        }
    } else {
        Bytes mine;
        mine.reserve(owned_count_ * (sizeof(GatheredParticle) + extras.size() * sizeof(double)));
        for (std::size_t i = 0; i < particles.size(); ++i) {
            if (owned_[i]) append_with_extras(mine, record(i), particles, i, extras);
        }
        const std::vector<Bytes> all = comm_.gather_to_root(std::move(mine));
        if (comm_.rank() != 0) return gathered;
        start();
        for (const Bytes& from : all) for_each_with_extras<GatheredParticle>(from, extras.size(), place);
    }
    if (count != global_count) {
        throw std::logic_error("gathered " + std::to_string(count) + " particles of " + std::to_string(global_count));
    }
    if (count < id_range) {
        std::vector<std::uint8_t> gone(id_range);
        for (std::size_t k = 0; k < id_range; ++k) gone[k] = present[k] ? 0 : 1;
        gathered.remove(gone);
    }
    return gathered;
}

}  // namespace sph
