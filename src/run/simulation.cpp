#include "sph/run/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "sph/model/initial_conditions.hpp"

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

// The busiest rank owning more than 10 % above the mean triggers a rebalance.
constexpr double rebalance_threshold = 1.1;
constexpr long balance_check_interval = 8;

}  // namespace

Simulation::Simulation(const Scene& scene, Comm& comm)
    : scene_(scene),
      comm_(comm),
      kernels_(scene.params.h),
      grid_(scene.params.h, scene.box),
      decomposition_(comm.size(), grid_.domain_columns()),
      accelerations_(scene.params, scene.terms),
      walls_{scene.walls, scene.box, scene.params.h, scene.params.e, scene.stepping.scheme == Scheme::second_order},
      total_samples_(step_count(scene.params)),
      send_slots_(comm.size()),
      recv_slots_(comm.size()) {
    stage_.exchange_particles = timers_.add("migrate and halo");
    stage_.bin = timers_.add("bin");
    stage_.density = timers_.add("density");
    stage_.exchange_densities = timers_.add("halo densities");
    stage_.pressure = timers_.add("pressure");
    stage_.forces = timers_.add("forces");
    stage_.survey = timers_.add("survey and keep");
    stage_.integrate = timers_.add("integrate");
    stage_.walls = timers_.add("walls");
    stage_.energies = timers_.add("energies");

    // Every rank generates the same initial set (it depends only on the scene) and starts with a
    // round-robin share of it; the first rebalance then cuts strips at the count quantiles.
    const auto positions = initial_positions(scene_);
    global_count_ = positions.size();
    for (std::size_t id = 0; id < positions.size(); ++id) {
        if (static_cast<int>(id % static_cast<std::size_t>(comm_.size())) != comm_.rank()) continue;
        append_particle(particles_, MovingParticle{positions[id][0], positions[id][1], scene_.particles.velocity[0],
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
    ExactSum drop;
    const double h = scene_.params.h;
    const double g = scene_.terms.has(Term::gravity) ? scene_.params.g : 0.0;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        if (is_owned_[k]) drop.add(fall_height(scene_.box, h, g, particles_.y[k]));
    }
    sum_all(comm_, {&drop});
    initial_elastic_ = elastic_energy();
    energy_scale_ = energies_.kinetic + initial_elastic_ + mass_ * std::abs(g) * std::max(drop.value(), 0.0);
}

double Simulation::elastic_energy() const {
    // Per unit mass, the integral of p / rho^2 from rho0 to rho with p = k (rho - rho0).
    if (!scene_.terms.has(Term::pressure)) return 0.0;
    ExactSum elastic;
    const double rho0 = scene_.params.rho0;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        const double ratio = particles_.rho[k] / rho0;
        if (is_owned_[k]) elastic.add(std::log(ratio) + 1.0 / ratio - 1.0);
    }
    sum_all(comm_, {&elastic});
    return mass_ * scene_.params.k * elastic.value();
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
    if (stopped_) throw std::logic_error("Simulation::step after the run went unstable");
    prepare_neighbours(mass_);
    {
        auto timer = timers_.time(stage_.forces);
        if (scene_.stepping.scheme == Scheme::second_order) {
            // Velocities at the whole step, predicted with last step's acceleration: the viscous
            // force is then second order in dt instead of lagging by half a step.
            const std::size_t n = particles_.size();
            viscous_vx_.resize(n);
            viscous_vy_.resize(n);
            const double half = 0.5 * dt_;
            for (std::size_t i = 0; i < n; ++i) {
                viscous_vx_[i] = particles_.vx[i] + half * particles_.ax[i];
                viscous_vy_[i] = particles_.vy[i] + half * particles_.ay[i];
            }
            accelerations_.compute(particles_, grid_, volume_, viscous_vx_.data(), viscous_vy_.data());
        } else {
            accelerations_.compute(particles_, grid_, volume_);
        }
    }
    {
        auto timer = timers_.time(stage_.survey);
        survey_state();
        keep_good_state();
    }
    const double dt = choose_dt();
    // Leap-frog with velocities at half steps: the first kick spans half a step, later ones
    // half of the previous step and half of this one (just dt when steps are equal).
    const double kick_dt = steps_done_ == 0 ? 0.5 * dt : 0.5 * (dt_ + dt);
    const auto* counted = comm_.size() == 1 ? nullptr : &is_owned_;
    {
        auto timer = timers_.time(stage_.integrate);
        kick(particles_, kick_dt);
    }
    {
        auto timer = timers_.time(stage_.walls);
        walls_.before_drift(particles_, tally_.wall_removed, counted);
    }
    {
        auto timer = timers_.time(stage_.integrate);
        drift(particles_, dt);
    }
    {
        auto timer = timers_.time(stage_.walls);
        walls_.after_drift(particles_, dt, tally_.wall_removed, counted);
    }
    dt_ = dt;
    ++steps_done_;
    if (scene_.stepping.mode == DtMode::fixed) {
        samples_done_ = steps_done_;
        time_ = static_cast<double>(steps_done_) * scene_.params.dt;
    } else if (at_sample_) {
        ++samples_done_;
        time_ = static_cast<double>(samples_done_) * scene_.params.dt;
    } else {
        time_ += dt;
    }
    auto timer = timers_.time(stage_.energies);
    energies_ = measure_energies();
    check_new_state();
}

void Simulation::survey_state() {
    // The state at the start of the step, once its densities and accelerations are known: what the
    // limits need and what tells a blow-up, in one reduction.
    double max_acceleration2 = 0.0, max_density = 0.0, min_density = no_limit;
    bool non_finite = false;
    // |rho - rho0| / rho0 in whole units of 2^-30, summed as integers: exact in any order, so the
    // mean in run.json is the same on any number of ranks (deviations beyond 64 count as 64).
    std::int64_t deviation_units = 0;
    const double rho0 = scene_.params.rho0;
    const Particles& p = particles_;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!is_owned_[i]) continue;
        const double acceleration2 = p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i];
        non_finite |= !std::isfinite(acceleration2 + p.rho[i]);
        max_acceleration2 = std::max(max_acceleration2, acceleration2);
        max_density = std::max(max_density, p.rho[i]);
        min_density = std::min(min_density, p.rho[i]);
        deviation_units += static_cast<std::int64_t>(std::min(std::abs(p.rho[i] - rho0) / rho0, 64.0) * 0x1p30);
    }
    double reduced[] = {max_acceleration2, max_density, -min_density, non_finite ? 1.0 : 0.0};
    comm_.max_all(reduced);
    const double max_acceleration = std::sqrt(reduced[0]);
    max_density = reduced[1];
    min_density = -reduced[2];
    // Both halves are exact doubles (the high one a multiple of 2^32 below 2^63).
    tally_.density_deviation.add(static_cast<double>(deviation_units - (deviation_units & 0xffffffff)));
    tally_.density_deviation.add(static_cast<double>(deviation_units & 0xffffffff));
    tally_.max_density_deviation =
        std::max({tally_.max_density_deviation, (max_density - rho0) / rho0, (rho0 - min_density) / rho0});
    tally_.max_density = std::max(tally_.max_density, max_density);
    limits_ = step_limits(scene_.params, scene_.terms, max_speed_now_, max_acceleration);

    if (reduced[3] != 0.0) fail("non-finite");
    if (steps_done_ == 1) baseline_ = {energies_.total, elastic_energy(), true};
    if (max_density > scene_.stepping.blow_up_density * rho0) fail("density");
}

void Simulation::keep_good_state() {
    // The state at the start of this step passed the survey: keep it, owned particles only.
    Particles& kept = good_.particles;
    if (comm_.size() == 1) {
        kept.x = particles_.x;
        kept.y = particles_.y;
        kept.vx = particles_.vx;
        kept.vy = particles_.vy;
        kept.rho = particles_.rho;
        kept.p = particles_.p;
        kept.id = particles_.id;
    } else {
        kept.resize(owned_count_);
        std::size_t k = 0;
        for (std::size_t i = 0; i < particles_.size(); ++i) {
            if (!is_owned_[i]) continue;
            kept.x[k] = particles_.x[i];
            kept.y[k] = particles_.y[i];
            kept.vx[k] = particles_.vx[i];
            kept.vy[k] = particles_.vy[i];
            kept.rho[k] = particles_.rho[i];
            kept.p[k] = particles_.p[i];
            kept.id[k] = particles_.id[i];
            ++k;
        }
    }
    good_.energies = energies_;
    good_.limits = limits_;
    good_.tally = tally_;
    good_.steps = steps_done_;
    good_.samples = samples_done_;
    good_.time = time_;
    good_.at_sample = at_sample_;
    good_.kept = true;
}

double Simulation::choose_dt() {
    int binding = -1;
    const double interval = scene_.params.dt;
    if (scene_.stepping.mode == DtMode::fixed) {
        if (first_excess_.step < 0) {
            int limit = 0;
            const double bound = stable_step(limits_, &limit);
            if (interval > bound) first_excess_ = {steps_done_ + 1, time_, interval, bound, limit};
        }
        tally_.record.add(interval, limits_, -1);
        at_sample_ = true;
        return interval;
    }
    double dt = stable_step(limits_, &binding);
    const double stable = dt;
    const double most = scene_.stepping.dt_max > 0 ? std::min(scene_.stepping.dt_max, interval) : interval;
    if (dt >= most) {
        dt = most;
        binding = -1;
    }
    // A step a million times shorter than the output interval means the limits ran away.
    if (!(dt >= 1e-6 * interval)) fail("step collapse");
    // Land on the next output time exactly; split the rest evenly rather than leave a sliver. A
    // whole interval from an output time is taken as it is, so that where no limit binds the steps
    // are those of fixed mode, to the bit (the difference of two output times may round either way).
    const double remaining = static_cast<double>(samples_done_ + 1) * interval - time_;
    const bool whole_interval = at_sample_ && dt == interval;
    at_sample_ = whole_interval || dt >= remaining * (1.0 - 1e-12);
    if (whole_interval) {
        dt = interval;
    } else if (at_sample_) {
        dt = remaining;
    } else if (2.0 * dt > remaining) {
        dt = 0.5 * remaining;
    }
    // A step shortened to land on an output time was not set by its limit.
    if (dt < stable) binding = -1;
    tally_.record.add(dt, limits_, binding);
    return dt;
}

void Simulation::fail(const std::string& problem) {
    // Collective, on the state that failed; empty on ranks other than 0.
    std::string message = diagnosis(problem);
    if (good_.kept) {
        particles_ = std::move(good_.particles);
        // Accelerations are not kept (nothing after a failure reads them): zeros, not garbage.
        particles_.ax.assign(particles_.size(), 0.0);
        particles_.ay.assign(particles_.size(), 0.0);
        is_owned_.assign(particles_.size(), 1);
        owned_count_ = particles_.size();
        energies_ = good_.energies;
        steps_done_ = good_.steps;
        samples_done_ = good_.samples;
        time_ = good_.time;
        at_sample_ = good_.at_sample;
        tally_ = good_.tally;
    }
    stopped_ = true;
    instability_ = message;
    throw Unstable(message);
}

namespace {

// The particle a diagnosis names, and what is wrong with it.
struct Culprit {
    double value;  ///< the offending value; for non-finite fields, minus the id (lowest id wins)
    std::int64_t id;
    int field;  ///< 0 position, 1 velocity, 2 density, 3 acceleration
};

constexpr const char* field_names[] = {"position", "velocity", "density", "acceleration"};

}  // namespace

std::string Simulation::diagnosis(const std::string& problem) {
    const Particles& p = particles_;
    Culprit worst{-no_limit, -1, 0};
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!is_owned_[i]) continue;
        Culprit c{-no_limit, p.id[i], 0};
        if (problem == "non-finite") {
            const bool bad[] = {!std::isfinite(p.x[i] + p.y[i]), !std::isfinite(p.vx[i] + p.vy[i]),
                                !std::isfinite(p.rho[i]), !std::isfinite(p.ax[i] + p.ay[i])};
            for (int f = 3; f >= 0; --f) {
                if (bad[f]) c = {-static_cast<double>(p.id[i]), p.id[i], f};
            }
        } else if (problem == "density") {
            c = {p.rho[i], p.id[i], 2};
        } else if (problem == "speed" || problem == "energy") {
            c = {std::hypot(p.vx[i], p.vy[i]), p.id[i], 1};
        } else {
            c = {std::hypot(p.ax[i], p.ay[i]), p.id[i], 3};
        }
        if (c.value > worst.value) worst = c;
    }
    const auto* raw = reinterpret_cast<const std::byte*>(&worst);
    const auto all = comm_.gather_to_root(Bytes(raw, raw + sizeof worst));
    if (comm_.rank() != 0) return "";
    for (const Bytes& from : all) {
        Culprit c;
        std::memcpy(&c, from.data(), sizeof c);
        if (c.value > worst.value) worst = c;
    }

    const ModelParams& params = scene_.params;
    char what[400];
    if (problem == "non-finite" && worst.id < 0) {
        std::snprintf(what, sizeof what, "the energies are not finite (too large to sum)");
    } else if (problem == "non-finite") {
        std::snprintf(what, sizeof what, "particle %lld has a non-finite %s", static_cast<long long>(worst.id),
                      field_names[worst.field]);
    } else if (problem == "speed") {
        std::snprintf(what, sizeof what, "particle %lld moves at %.3g m/s, beyond %g x the reference speed %.3g m/s",
                      static_cast<long long>(worst.id), worst.value, scene_.stepping.blow_up_speed,
                      reference_speed(scene_));
    } else if (problem == "energy") {
        std::snprintf(what, sizeof what,
                      "E_k + E_p rose to %.4g J/m, above its value after step 1, %.4g J/m, by more than the elastic "
                      "energy then, %.3g J/m, and %g %% of the energy scale %.3g J/m (fastest: particle %lld at %.3g m/s)",
                      energies_.total, baseline_.total, baseline_.elastic, 100 * energy_growth_tolerance, energy_scale_,
                      static_cast<long long>(worst.id), worst.value);
    } else if (problem == "density") {
        std::snprintf(what, sizeof what, "particle %lld is packed to %.4g kg/m^3, beyond %g x rho0 = %.4g kg/m^3",
                      static_cast<long long>(worst.id), worst.value, scene_.stepping.blow_up_density,
                      scene_.stepping.blow_up_density * params.rho0);
    } else {
        std::snprintf(what, sizeof what,
                      "particle %lld accelerates at %.3g m/s^2: the stable step fell below a millionth of dt",
                      static_cast<long long>(worst.id), worst.value);
    }
    // Which bound the step that led here broke, judged at the last good state.
    const StepLimits& limits = good_.kept ? good_.limits : limits_;
    int broken = 0;
    double worst_ratio = 0.0;
    for (int which = 0; which < 3; ++which) {
        const double ratio = dt_ / (stability_coefficients.of(which) * limit_of(limits, which));
        if (ratio > worst_ratio) {
            worst_ratio = ratio;
            broken = which;
        }
    }
    const double stable = stable_step(limits);
    char why[400];
    std::snprintf(why, sizeof why, "dt = %.3g s was %.3g x the %s bound (%g x the %s limit %.3g s)%s; a stable dt is <= %.3g s",
                  dt_, worst_ratio, limit_names[broken], stability_coefficients.of(broken), limit_names[broken],
                  limit_of(limits, broken), worst_ratio > 1.0 ? "" : ", within it", stable);
    char where[200];
    const long failed_step = good_.kept ? good_.steps + 1 : steps_done_;
    std::snprintf(where, sizeof where, "unstable at step %ld (t = %.6g s): ", failed_step, time_);
    char kept[200];
    if (good_.kept) {
        std::snprintf(kept, sizeof kept, "; stopped with the last good state, step %ld (t = %.6g s)", good_.steps,
                      good_.time);
    } else {
        std::snprintf(kept, sizeof kept, "; stopped with the initial state, which did not pass");
    }
    return std::string(where) + what + "; " + why + kept;
}

ErrorProxies Simulation::error_proxies() const {
    ExactSum deviation = tally_.density_deviation, removed = tally_.wall_removed;
    sum_all(comm_, {&deviation, &removed});
    ErrorProxies proxies;
    const double surveyed = static_cast<double>(global_count_) * static_cast<double>(tally_.record.steps());
    proxies.max_density_deviation = tally_.max_density_deviation;
    proxies.mean_density_deviation = surveyed > 0 ? deviation.value() * 0x1p-30 / surveyed : 0.0;
    proxies.wall_energy_removed = 0.5 * mass_ * removed.value();
    proxies.max_speed = tally_.max_speed;
    proxies.max_density = tally_.max_density;
    return proxies;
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
        if (is_owned_[k]) ++per_column[grid_.column_of(particles_.x[k])];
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
    // Accelerations cross only when the scheme needs them: 40 % more bytes otherwise.
    if (scene_.stepping.scheme == Scheme::second_order) {
        exchange_particles_as<AcceleratedParticle>();
    } else {
        exchange_particles_as<MovingParticle>();
    }
}

template <typename Record>
void Simulation::exchange_particles_as() {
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
        const int column = grid_.column_of(particles_.x[k]);
        if (column >= inner_begin && column < inner_end) {
            keep_[k] = 1;
            continue;
        }
        const int owner = decomposition_.owner_of_column(column);
        if (owner == self) {
            keep_[k] = 1;
        } else {
            append_record(outgoing[owner], record_of<Record>(particles_, k));
        }
        for (const int r : decomposition_.halo_ranks(column)) {
            if (r == self) {
                keep_[k] = 1;  // leaving, but this rank still needs it as halo
            } else {
                append_record(outgoing[r], record_of<Record>(particles_, k));
            }
        }
    }
    const auto incoming = comm_.exchange(outgoing);
    for (const Bytes& from : incoming) {
        for (const auto& m : records_of<Record>(from)) {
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
    double fastest2 = 0.0;
    bool non_finite = false;
    const std::size_t n = particles_.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_owned_[i]) continue;
        const double speed2 = particles_.vx[i] * particles_.vx[i] + particles_.vy[i] * particles_.vy[i];
        speed_squared.add(speed2);
        height.add(particles_.y[i]);
        fastest2 = std::max(fastest2, speed2);
        non_finite |= !std::isfinite(particles_.x[i] + particles_.y[i] + speed2);
    }
    sum_all(comm_, {&speed_squared, &height});
    // The state's largest speed, for the blow-up check now and the acoustic limit of the next step.
    double reduced[] = {fastest2, non_finite ? 1.0 : 0.0};
    comm_.max_all(reduced);
    max_speed_now_ = std::sqrt(reduced[0]);
    motion_non_finite_ = reduced[1] != 0.0 || !std::isfinite(reduced[0]);
    tally_.max_speed = std::max(tally_.max_speed, max_speed_now_);
    const double g = scene_.terms.has(Term::gravity) ? scene_.params.g : 0.0;
    Energies energies;
    energies.kinetic = 0.5 * mass_ * speed_squared.value();
    energies.potential = mass_ * g * height.value();
    energies.total = energies.kinetic + energies.potential;
    return energies;
}

void Simulation::check_new_state() {
    // Before any observer sees the state: nothing non-finite or blown up reaches a file.
    if (motion_non_finite_ || !std::isfinite(energies_.total)) fail("non-finite");
    if (max_speed_now_ > scene_.stepping.blow_up_speed * reference_speed(scene_)) fail("speed");
    // Walls and viscosity only take energy, and pressure can only give back what compression
    // stored: more than that, beyond the discretisation error, is energy made by the scheme.
    if (baseline_.set &&
        energies_.total - baseline_.total > baseline_.elastic + energy_growth_tolerance * energy_scale_) {
        fail("energy");
    }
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
