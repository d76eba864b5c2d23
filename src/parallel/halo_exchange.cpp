#include "sph/parallel/halo_exchange.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sph/parallel/records.hpp"

namespace sph {
namespace {

// What crosses between ranks for a particle that moves or is copied as halo.
struct MovingParticle {
    double x, y, vx, vy;
    std::int64_t id;
};

// The second-order scheme's prediction also needs the last step's acceleration.
struct AcceleratedParticle {
    MovingParticle motion;
    double ax, ay;
};

// What rank 0 gathers for observers that need the whole set.
struct GatheredParticle {
    double x, y, vx, vy, rho, p;
    std::int64_t id;
};

template <typename Record>
Record record_of(const Particles& p, std::size_t i) {
    const MovingParticle motion{p.x[i], p.y[i], p.vx[i], p.vy[i], p.id[i]};
    if constexpr (std::is_same_v<Record, MovingParticle>) {
        return motion;
    } else {
        return {motion, p.ax[i], p.ay[i]};
    }
}

void append_particle(Particles& p, const MovingParticle& m, double ax = 0.0, double ay = 0.0) {
    p.x.push_back(m.x);
    p.y.push_back(m.y);
    p.vx.push_back(m.vx);
    p.vy.push_back(m.vy);
    p.ax.push_back(ax);
    p.ay.push_back(ay);
    p.id.push_back(m.id);
    for (auto* field : {&p.rho, &p.p}) field->push_back(0.0);
}

void append_particle(Particles& p, const AcceleratedParticle& m) {
    append_particle(p, m.motion, m.ax, m.ay);
}

}  // namespace

HaloExchange::HaloExchange(Comm& comm, bool carry_accelerations)
    : comm_(comm), carry_accelerations_(carry_accelerations) {}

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
    if (carry_accelerations_) {
        exchange_as<AcceleratedParticle>(particles, blocks, grid, every_rank);
    } else {
        exchange_as<MovingParticle>(particles, blocks, grid, every_rank);
    }
}

template <typename Record>
void HaloExchange::exchange_as(Particles& particles, const BlockDecomposition& blocks, const CellGrid& grid,
                               bool every_rank) {
    // Receivers tell owned from halo by the cell, with the same cuts as everyone.
    const int self = comm_.rank();
    const std::vector<int>& neighbours = blocks.neighbours(self);
    std::vector<Bytes> to_neighbour(neighbours.size());
    // Ranks beyond the neighbours: after the cuts moved or a state was shared out anew, or a
    // particle that crossed a whole block in one step.
    std::map<int, Bytes> to_far_rank;
    const auto send = [&](int rank, const Record& record) {
        const auto near = std::find(neighbours.begin(), neighbours.end(), rank);
        append_record(near != neighbours.end() ? to_neighbour[near - neighbours.begin()] : to_far_rank[rank], record);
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
        const Record record = record_of<Record>(particles, k);
        if (owner == self) {
            keep_[k] = 1;
        } else {
            send(owner, record);
        }
        for (const int r : blocks.halo_ranks(column, row)) {
            if (r == self) {
                keep_[k] = 1;  // leaving, but this rank still needs it as halo
            } else {
                send(r, record);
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
    for (const Bytes& from : incoming) {
        for (const auto& m : records_of<Record>(from)) {
            append_particle(particles, m);
            keep_.push_back(1);
        }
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

namespace {

// The whole state a restart needs also has the accelerations (the second-order scheme's).
struct GatheredState {
    GatheredParticle particle;
    double ax, ay;
};

template <typename Record>
Record gathered_record(const Particles& p, std::size_t i) {
    const GatheredParticle g{p.x[i], p.y[i], p.vx[i], p.vy[i], p.rho[i], p.p[i], p.id[i]};
    if constexpr (std::is_same_v<Record, GatheredParticle>) {
        return g;
    } else {
        return {g, p.ax[i], p.ay[i]};
    }
}

template <typename Record>
std::int64_t gathered_id(const Record& record) {
    if constexpr (std::is_same_v<Record, GatheredParticle>) {
        return record.id;
    } else {
        return record.particle.id;
    }
}

template <typename Record>
void place_gathered(Particles& into, const Record& record) {
    const GatheredParticle* g = nullptr;
    if constexpr (std::is_same_v<Record, GatheredParticle>) {
        g = &record;
    } else {
        g = &record.particle;
    }
    const auto slot = static_cast<std::size_t>(g->id);
    into.x[slot] = g->x;
    into.y[slot] = g->y;
    into.vx[slot] = g->vx;
    into.vy[slot] = g->vy;
    into.rho[slot] = g->rho;
    into.p[slot] = g->p;
    into.id[slot] = g->id;
    if constexpr (!std::is_same_v<Record, GatheredParticle>) {
        into.ax[slot] = record.ax;
        into.ay[slot] = record.ay;
    }
}

}  // namespace

// Placed by id into `id_range` slots, then closed up over the ids that are gone (particles a
// run excluded): id order in one pass, with no sort.
template <typename Record>
Particles HaloExchange::gather_as(const Particles& particles, std::size_t global_count, std::size_t id_range) const {
    Particles gathered;
    std::vector<std::uint8_t> present;
    std::size_t count = 0;
    const auto place = [&](const Record& record) {
        place_gathered(gathered, record);
        present[static_cast<std::size_t>(gathered_id(record))] = 1;
        ++count;
    };
    const auto start = [&] {
        gathered.resize(id_range);
        present.assign(id_range, 0);
    };
    if (comm_.size() == 1) {  // no bytes to pack for a rank that gathers from itself
        start();
        for (std::size_t i = 0; i < particles.size(); ++i) place(gathered_record<Record>(particles, i));
    } else {
        std::vector<Record> mine;
        mine.reserve(owned_count_);
        for (std::size_t i = 0; i < particles.size(); ++i) {
            if (owned_[i]) mine.push_back(gathered_record<Record>(particles, i));
        }
        const auto all = gather_records<Record>(comm_, mine);
        if (comm_.rank() != 0) return gathered;
        start();
        for (const auto& from : all) {
            for (const Record& record : from) place(record);
        }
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

Particles HaloExchange::gather(const Particles& particles, std::size_t global_count, std::size_t id_range,
                               bool with_accelerations) const {
    return with_accelerations ? gather_as<GatheredState>(particles, global_count, id_range)
                              : gather_as<GatheredParticle>(particles, global_count, id_range);
}

}  // namespace sph
