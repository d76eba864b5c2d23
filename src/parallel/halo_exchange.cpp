#include "sph/parallel/halo_exchange.hpp"

#include <algorithm>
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
    : comm_(comm), carry_accelerations_(carry_accelerations), send_slots_(comm.size()), recv_slots_(comm.size()) {}

void HaloExchange::own_all(std::size_t slots) {
    owned_.assign(slots, 1);
    owned_count_ = slots;
}

void HaloExchange::drop(const std::vector<std::uint8_t>& gone) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < owned_.size(); ++k) {
        if (!gone[k]) owned_[kept++] = owned_[k];
    }
    owned_.resize(kept);
    owned_count_ = static_cast<std::size_t>(std::count(owned_.begin(), owned_.end(), std::uint8_t{1}));
}

void HaloExchange::exchange_particles(Particles& particles, const StripDecomposition& strips, const CellGrid& grid) {
    if (comm_.size() == 1) return;
    if (carry_accelerations_) {
        exchange_as<AcceleratedParticle>(particles, strips, grid);
    } else {
        exchange_as<MovingParticle>(particles, strips, grid);
    }
}

template <typename Record>
void HaloExchange::exchange_as(Particles& particles, const StripDecomposition& strips, const CellGrid& grid) {
    // Receivers tell owned from halo by the column, with the same cuts as everyone.
    const int self = comm_.rank();
    std::vector<Bytes> outgoing(comm_.size());
    keep_.assign(particles.size(), 0);
    // Columns strictly inside this rank's strip: their particles stay and nobody needs them.
    const int inner_begin = strips.cut(self) + 1, inner_end = strips.cut(self + 1) - 1;
    for (std::size_t k = 0; k < particles.size(); ++k) {
        if (!owned_[k]) continue;  // last step's halo copy: its owner sends a fresh one
        const int column = grid.column_of(particles.x[k]);
        if (column >= inner_begin && column < inner_end) {
            keep_[k] = 1;
            continue;
        }
        const int owner = strips.owner_of_column(column);
        if (owner == self) {
            keep_[k] = 1;
        } else {
            append_record(outgoing[owner], record_of<Record>(particles, k));
        }
        for (const int r : strips.halo_ranks(column)) {
            if (r == self) {
                keep_[k] = 1;  // leaving, but this rank still needs it as halo
            } else {
                append_record(outgoing[r], record_of<Record>(particles, k));
            }
        }
    }
    const auto incoming = comm_.exchange(outgoing);
    for (const Bytes& from : incoming) {
        for (const auto& m : records_of<Record>(from)) {
            append_particle(particles, m);
            keep_.push_back(1);
        }
    }
}

void HaloExchange::plan(std::size_t slots, const CellGrid& grid, const StripDecomposition& strips) {
    own_all(slots);
    if (comm_.size() == 1) return;
    const int self = comm_.rank();
    // Both sides walk the same global (cell, id) order, so the k-th value a rank sends to a
    // neighbour is the k-th halo slot that neighbour fills with values from it.
    for (int r = 0; r < comm_.size(); ++r) {
        send_slots_[r].clear();
        recv_slots_[r].clear();
    }
    // The cells are in (row, column) order: slots come out in ascending (cell, id) order.
    for (const Cell& cell : grid.cells()) {
        const int owner = strips.owner_of_column(cell.column);
        const IndexRange slots = cell.particles;
        if (owner == self) {
            for (const int r : strips.halo_ranks(cell.column)) {
                for (std::uint32_t k = slots.begin; k < slots.end; ++k) send_slots_[r].push_back(k);
            }
        } else {
            for (std::uint32_t k = slots.begin; k < slots.end; ++k) recv_slots_[owner].push_back(k);
            std::fill(owned_.begin() + slots.begin, owned_.begin() + slots.end, 0);
            owned_count_ -= slots.end - slots.begin;
        }
    }
}

void HaloExchange::exchange_field(std::vector<double>& field) {
    if (comm_.size() == 1) return;
    std::vector<Bytes> outgoing(comm_.size());
    for (int r = 0; r < comm_.size(); ++r) {
        for (const std::uint32_t k : send_slots_[r]) append_record(outgoing[r], field[k]);
    }
    const auto received = comm_.exchange(outgoing);
    for (int s = 0; s < comm_.size(); ++s) {
        const auto values = records_of<double>(received[s]);
        if (values.size() != recv_slots_[s].size()) {
            throw std::logic_error("halo values from rank " + std::to_string(s) + " do not match its halo");
        }
        for (std::size_t n = 0; n < values.size(); ++n) field[recv_slots_[s][n]] = values[n];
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
