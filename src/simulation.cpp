#include "sph/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sph/initial_conditions.hpp"

namespace sph {
namespace {

// What crosses between ranks for a particle that moves or is copied as halo.
struct MovingParticle {
    double x, y, vx, vy;
    std::int64_t id;
};

// What rank 0 gathers for observers that need the whole set.
struct GatheredParticle {
    double x, y, vx, vy, rho, p;
    std::int64_t id;
};

template <typename Record>
void append_record(Bytes& bytes, const Record& record) {
    const auto* raw = reinterpret_cast<const std::byte*>(&record);
    bytes.insert(bytes.end(), raw, raw + sizeof record);
}

template <typename Record>
std::vector<Record> records_of(const Bytes& bytes) {
    std::vector<Record> records(bytes.size() / sizeof(Record));
    if (!records.empty()) std::memcpy(records.data(), bytes.data(), records.size() * sizeof(Record));
    return records;
}

MovingParticle moving(const Particles& p, std::size_t i) {
    return {p.x[i], p.y[i], p.vx[i], p.vy[i], p.id[i]};
}

void append_particle(Particles& p, const MovingParticle& m) {
    p.x.push_back(m.x);
    p.y.push_back(m.y);
    p.vx.push_back(m.vx);
    p.vy.push_back(m.vy);
    p.id.push_back(m.id);
    for (auto* field : {&p.rho, &p.p, &p.ax, &p.ay}) field->push_back(0.0);
}

// The busiest rank owning more than 10 % above the mean triggers a rebalance.
constexpr double rebalance_threshold = 1.1;
constexpr long balance_check_interval = 8;

}  // namespace

Simulation::Simulation(const Scene& scene, Comm& comm)
    : scene_(scene),
      comm_(comm),
      kernels_(scene.params.h),
      grid_(scene.params.h),
      decomposition_(comm.size(), grid_.domain_columns()),
      accelerations_(scene.params, scene.terms),
      walls_{scene.walls, scene.params.h, scene.params.e},
      total_steps_(step_count(scene.params)),
      send_slots_(comm.size()),
      recv_slots_(comm.size()) {
    stage_.exchange_particles = timers_.add("migrate and halo");
    stage_.bin = timers_.add("bin");
    stage_.density = timers_.add("density");
    stage_.exchange_densities = timers_.add("halo densities");
    stage_.pressure = timers_.add("pressure");
    stage_.forces = timers_.add("forces");
    stage_.integrate = timers_.add("integrate");
    stage_.walls = timers_.add("walls");
    stage_.energies = timers_.add("energies");

    // Every rank generates the same initial set (it depends only on the scene) and starts with a
    // round-robin share of it; the first rebalance then cuts strips at the count quantiles.
    const auto positions = initial_positions(scene_);
    global_count_ = positions.size();
    for (std::size_t id = 0; id < positions.size(); ++id) {
        if (static_cast<int>(id % static_cast<std::size_t>(comm_.size())) != comm_.rank()) continue;
        append_particle(particles_, {positions[id][0], positions[id][1], scene_.particles.velocity[0],
                                     scene_.particles.velocity[1], static_cast<std::int64_t>(id)});
    }
    is_owned_.assign(particles_.size(), 1);
    owned_count_ = particles_.size();
    rebalance();
    balance_.rebalances = 0;

    // Mass rescaling: densities with m = 1, then m = N rho0 / sum rho over the owned particles,
    // summed exactly so that the result does not depend on the order or the number of ranks.
    prepare_neighbours(1.0);
    ExactSum density_sum;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        if (is_owned_[k]) density_sum.add(particles_.rho[k]);
    }
    sum_all(comm_, {&density_sum});
    mass_ = static_cast<double>(global_count_) * scene_.params.rho0 / density_sum.value();
    // The positions (and the halo) are those of the first pass: only the densities change.
    compute_density(particles_, grid_, kernels_, mass_);
    exchange_densities();
    compute_pressure(particles_, scene_.params.k, scene_.params.rho0, mass_, volume_);
    energies_ = measure_energies();
}

void Simulation::prepare_neighbours(double mass) {
    {
        auto timer = timers_.time(stage_.exchange_particles);
        rebalance_if_needed();
        exchange_particles();
    }
    {
        auto timer = timers_.time(stage_.bin);
        grid_.bin(particles_, comm_.size() == 1 ? nullptr : &keep_);
        classify_slots();
    }
    {
        auto timer = timers_.time(stage_.density);
        compute_density(particles_, grid_, kernels_, mass);
    }
    {
        auto timer = timers_.time(stage_.exchange_densities);
        exchange_densities();
    }
    {
        // Pressure follows from density by the equation of state, so halo copies compute it
        // themselves from the density their owner sent: the same bits as the owner's.
        auto timer = timers_.time(stage_.pressure);
        compute_pressure(particles_, scene_.params.k, scene_.params.rho0, mass, volume_);
    }
}

void Simulation::step() {
    const double dt = scene_.params.dt;
    // The first step only uses dt / 2 for the velocity, so that velocities live at half steps.
    const double kick_dt = steps_done_ == 0 ? 0.5 * dt : dt;
    prepare_neighbours(mass_);
    {
        auto timer = timers_.time(stage_.forces);
        accelerations_.compute(particles_, grid_, kernels_, volume_);
    }
    {
        auto timer = timers_.time(stage_.integrate);
        kick(particles_, kick_dt);
    }
    {
        auto timer = timers_.time(stage_.walls);
        walls_.before_drift(particles_);
    }
    {
        auto timer = timers_.time(stage_.integrate);
        drift(particles_, dt);
    }
    {
        auto timer = timers_.time(stage_.walls);
        walls_.after_drift(particles_);
    }
    ++steps_done_;
    auto timer = timers_.time(stage_.energies);
    energies_ = measure_energies();
}

void Simulation::rebalance_if_needed() {
    // Particles cross less than a cell per step: a look every few steps keeps the balance while
    // saving a reduction on the others.
    if (comm_.size() == 1 || steps_done_ % balance_check_interval != 0) return;
    const double most = comm_.max_all(static_cast<double>(owned_count_));
    const double mean = static_cast<double>(global_count_) / comm_.size();
    balance_.last_imbalance = mean > 0 ? most / mean : 1.0;
    imbalance_sum_ += balance_.last_imbalance;
    balance_.mean_imbalance = imbalance_sum_ / static_cast<double>(++imbalance_samples_);
    // No cut can do better than ceil(N / P) on the busiest rank.
    const double ideal = std::ceil(mean);
    if (balance_.last_imbalance > rebalance_threshold && most > ideal) rebalance();
}

void Simulation::rebalance() {
    std::vector<std::int64_t> per_column(decomposition_.columns(), 0);
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        if (is_owned_[k]) ++per_column[grid_.cell_coordinate(particles_.x[k])];
    }
    comm_.sum_all(per_column);
    auto cuts = StripDecomposition::balanced_cuts(per_column, comm_.size());
    // Every rank sees the same histogram, so every rank takes the same decision.
    if (StripDecomposition::busiest(per_column, cuts) <
        StripDecomposition::busiest(per_column, decomposition_.cuts())) {
        decomposition_.set_cuts(std::move(cuts));
        ++balance_.rebalances;
    }
}

void Simulation::exchange_particles() {
    if (comm_.size() == 1) return;
    // One pass and one exchange for both migration and halo: each owned particle goes to the
    // rank that owns its column now, and a copy to every rank that needs that column as halo.
    // Receivers tell owned from halo by the column, with the same cuts as everyone.
    const int self = comm_.rank();
    std::vector<Bytes> outgoing(comm_.size());
    keep_.assign(particles_.size(), 0);
    // Columns strictly inside this rank's strip: their particles stay and nobody needs them.
    const int inner_begin = decomposition_.cut(self) + 1, inner_end = decomposition_.cut(self + 1) - 1;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        if (!is_owned_[k]) continue;  // last step's halo copy: its owner sends a fresh one
        const int column = grid_.cell_coordinate(particles_.x[k]);
        if (column >= inner_begin && column < inner_end) {
            keep_[k] = 1;
            continue;
        }
        const int owner = decomposition_.owner_of_column(column);
        if (owner == self) {
            keep_[k] = 1;
        } else {
            append_record(outgoing[owner], moving(particles_, k));
        }
        for (const int r : decomposition_.halo_ranks(column)) {
            if (r == self) {
                keep_[k] = 1;  // leaving, but this rank still needs it as halo
            } else {
                append_record(outgoing[r], moving(particles_, k));
            }
        }
    }
    const auto incoming = comm_.exchange(outgoing);
    for (const Bytes& from : incoming) {
        for (const auto& m : records_of<MovingParticle>(from)) {
            append_particle(particles_, m);
            keep_.push_back(1);
        }
    }
}

void Simulation::classify_slots() {
    const int self = comm_.rank();
    is_owned_.assign(particles_.size(), 1);
    owned_count_ = particles_.size();
    if (comm_.size() == 1) return;
    // Both sides walk the same global (cell, id) order, so the k-th density a rank sends to a
    // neighbour is the k-th halo slot that neighbour fills with densities from it.
    for (int r = 0; r < comm_.size(); ++r) {
        send_slots_[r].clear();
        recv_slots_[r].clear();
    }
    // Only columns that another rank owns or needs as halo have slots to list: the strip's edges.
    std::vector<int> edge_columns;
    for (int column = 0; column < grid_.columns(); ++column) {
        const int global = grid_.first_column() + column;
        if (decomposition_.owner_of_column(global) != self || !decomposition_.halo_ranks(global).empty()) {
            edge_columns.push_back(column);
        }
    }
    // Rows outer, columns inner: slots come out in ascending (cell, id) order.
    for (int row = 0; row < grid_.rows(); ++row) {
        for (const int column : edge_columns) {
            const IndexRange cell = grid_.cell(column, row);
            const int global = grid_.first_column() + column;
            const int owner = decomposition_.owner_of_column(global);
            if (owner == self) {
                for (const int r : decomposition_.halo_ranks(global)) {
                    for (std::uint32_t k = cell.begin; k < cell.end; ++k) send_slots_[r].push_back(k);
                }
            } else {
                for (std::uint32_t k = cell.begin; k < cell.end; ++k) recv_slots_[owner].push_back(k);
                std::fill(is_owned_.begin() + cell.begin, is_owned_.begin() + cell.end, 0);
                owned_count_ -= cell.end - cell.begin;
            }
        }
    }
}

void Simulation::exchange_densities() {
    if (comm_.size() == 1) return;
    std::vector<Bytes> densities(comm_.size());
    for (int r = 0; r < comm_.size(); ++r) {
        for (const std::uint32_t k : send_slots_[r]) append_record(densities[r], particles_.rho[k]);
    }
    const auto received = comm_.exchange(densities);
    for (int s = 0; s < comm_.size(); ++s) {
        const auto values = records_of<double>(received[s]);
        if (values.size() != recv_slots_[s].size()) {
            throw std::logic_error("halo densities from rank " + std::to_string(s) + " do not match its halo");
        }
        for (std::size_t n = 0; n < values.size(); ++n) particles_.rho[recv_slots_[s][n]] = values[n];
    }
}

Energies Simulation::measure_energies() {
    ExactSum speed_squared, height;
    const std::size_t n = particles_.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_owned_[i]) continue;
        speed_squared.add(particles_.vx[i] * particles_.vx[i] + particles_.vy[i] * particles_.vy[i]);
        height.add(particles_.y[i]);
    }
    sum_all(comm_, {&speed_squared, &height});
    const double g = scene_.terms.gravity ? scene_.params.g : 0.0;
    Energies energies;
    energies.kinetic = 0.5 * mass_ * speed_squared.value();
    energies.potential = mass_ * g * height.value();
    energies.total = energies.kinetic + energies.potential;
    return energies;
}

Particles Simulation::gather() const {
    Particles gathered;
    const auto place = [&gathered](const GatheredParticle& g) {
        const auto slot = static_cast<std::size_t>(g.id);
        gathered.x[slot] = g.x;
        gathered.y[slot] = g.y;
        gathered.vx[slot] = g.vx;
        gathered.vy[slot] = g.vy;
        gathered.rho[slot] = g.rho;
        gathered.p[slot] = g.p;
        gathered.id[slot] = g.id;
    };
    const auto record = [this](std::size_t i) {
        return GatheredParticle{particles_.x[i],   particles_.y[i], particles_.vx[i], particles_.vy[i],
                                particles_.rho[i], particles_.p[i], particles_.id[i]};
    };
    if (comm_.size() == 1) {  // no bytes to pack for a rank that gathers from itself
        gathered.resize(global_count_);
        for (std::size_t i = 0; i < particles_.size(); ++i) place(record(i));
        return gathered;
    }
    Bytes mine;
    mine.reserve(owned_count_ * sizeof(GatheredParticle));
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        if (is_owned_[i]) append_record(mine, record(i));
    }
    const auto all = comm_.gather_to_root(mine);
    if (comm_.rank() != 0) return gathered;
    gathered.resize(global_count_);
    std::size_t count = 0;
    for (const Bytes& from : all) {
        for (const auto& g : records_of<GatheredParticle>(from)) {
            place(g);
            ++count;
        }
    }
    if (count != global_count_) {
        throw std::logic_error("gathered " + std::to_string(count) + " particles of " + std::to_string(global_count_));
    }
    return gathered;
}

}  // namespace sph
