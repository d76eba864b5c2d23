#include "sph/run/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "sph/model/initial_conditions.hpp"
#include "sph/run/diagnosis.hpp"

namespace sph {
Simulation::Simulation(const Scene& scene, Comm& comm, const Threading& threading)
    : scene_(with_resolved_sound_speed(scene)),
      comm_(comm),
      model_(scene_),
      grid_(support_radius(scene), scene.box),
      bands_(threading),
      balancer_(comm, grid_.domain_columns(), grid_.domain_rows()),
      halo_(comm, scene.stepping.scheme == Scheme::second_order, carries_density(scene)),
      accelerations_(scene_),
      walls_(walls_of(scene)),
      controller_(scene),
      guard_(scene_, 0.0),
      predict_velocities_(scene.stepping.scheme == Scheme::second_order) {
    stage_.exchange_particles = timers_.add("migrate and halo");
    stage_.bin = timers_.add("bin");
    stage_.density = timers_.add("density");
    stage_.exchange_densities = timers_.add("halo densities");
    stage_.pressure = timers_.add("pressure");
    stage_.forces = timers_.add("forces");
    stage_.survey = timers_.add("survey and keep");
    stage_.integrate = timers_.add("integrate");
    stage_.walls = timers_.add("walls");
    if (scene.exclude) stage_.exclude = timers_.add("exclude");
    stage_.energies = timers_.add("energies");

    // Every rank generates the same initial set (it depends only on the scene) and starts with a
    // round-robin share of it; the first cuts then fall at the count quantiles.
    const auto positions = initial_positions(scene_);
    global_count_ = id_range_ = positions.size();
    refuse_crowded_cells(positions);
    const auto ranks = static_cast<std::size_t>(comm_.size());
    for (std::size_t id = static_cast<std::size_t>(comm_.rank()); id < positions.size(); id += ranks) {
        particles_.x.push_back(positions[id][0]);
        particles_.y.push_back(positions[id][1]);
        particles_.vx.push_back(scene_.particles.velocity[0]);
        particles_.vy.push_back(scene_.particles.velocity[1]);
        particles_.id.push_back(static_cast<std::int64_t>(id));
    }
    for (auto* field : {&particles_.rho, &particles_.p, &particles_.ax, &particles_.ay, &particles_.rho_offset}) {
        field->assign(particles_.size(), 0.0);
    }
    halo_.own_all(particles_.size());
    balancer_.place(particles_, halo_.owned_slots(), grid_);

    if (const BoundaryParticles* walls = model_.walls(); walls != nullptr && comm_.size() > 1) {
        // A wall particle outside the box belongs to the cell at the box's edge next to it.
        for (std::size_t k = 0; k < walls->size(); ++k) {
            wall_cells_.push_back({grid_.column_of(walls->x()[k]), grid_.row_of(walls->y()[k])});
        }
    }
    if (const auto lattice_mass = model_.lattice_mass()) {
        // The consistent model's mass gives the resting bulk rho0 (consistent_model.hpp).
        mass_ = *lattice_mass;
        prepare_neighbours(mass_);
        if (carries_density(scene_)) model_.start_densities(particles_, initial_densities(scene_, positions));
        model_.pressures(particles_, mass_, bands_.threading());
    } else {
        // Mass rescaling: densities with m = 1, then m = N rho0 / sum rho over the owned particles,
        // summed exactly so that the result does not depend on the order or the number of ranks.
        prepare_neighbours(1.0);
        ExactSum density_sum;
        for (std::size_t k = 0; k < particles_.size(); ++k) {
            if (halo_.owned(k)) density_sum.add(particles_.rho[k]);
        }
        sum_all(comm_, {&density_sum});
        mass_ = static_cast<double>(global_count_) * scene_.params.rho0 / density_sum.value();
        // The positions (and the halo) are those of the first pass: only the densities change.
        model_.densities(particles_, grid_, bands_, mass_);
        halo_.exchange_field(particles_.rho);
        model_.pressures(particles_, mass_, bands_.threading());
    }
    const double g = scene_.terms.has(Term::gravity) ? scene_.params.g : 0.0;
    motion_ = survey_motion(particles_, halo_.owned_slots(), mass_, g, comm_);
    tally_.add(motion_);

    ExactSum drop;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        if (halo_.owned(k)) drop.add(fall_height(scene_.box, scene_.params.h, g, particles_.y[k]));
    }
    sum_all(comm_, {&drop});
    initial_elastic_ = elastic_energy();
    // At least what every particle falling one kernel radius frees: a fluid resting on the floor
    // has nothing to fall, yet its bounces on the wall line move energy at that scale, and a
    // scale of 0 would call any growth a blow-up.
    const double particles = static_cast<double>(global_count_);
    const double energy_scale = std::max(
        motion_.energies.kinetic + initial_elastic_ + mass_ * std::abs(g) * std::max(drop.value(), 0.0),
        particles * mass_ * std::abs(g) * scene_.params.h);
    guard_ = StabilityGuard(scene_, energy_scale);
    // The initial state passes the checks every later one must, or no step is taken.
    if (const auto problem = guard_.check_motion(motion_)) {
        const FailedState initial{scene_, motion_.energies, guard_.energy_scale(), guard_.baseline(),
                                  controller_.clock(), limits_, good_};
        throw BadInitialState(describe_initial_problem(*problem, particles_, halo_.owned_slots(), initial, comm_));
    }
}

void Simulation::refuse_crowded_cells(const std::vector<Point>& positions) const {
    // Every pair loop visits a cell's particles against its neighbours': a cell of thousands of
    // particles (a spacing far below h) makes each step quadratic in them, a run that writes
    // nothing for minutes. Counted on the whole set, the same on every rank.
    std::unordered_map<std::int64_t, std::uint32_t> per_cell;
    std::int64_t worst = -1;
    std::uint32_t most = 0;
    for (const Point& point : positions) {
        const std::int64_t cell = static_cast<std::int64_t>(grid_.row_of(point[1])) * grid_.domain_columns() +
                                  grid_.column_of(point[0]);
        if (const std::uint32_t count = ++per_cell[cell]; count > most) {
            most = count;
            worst = cell;
        }
    }
    if (most <= max_particles_per_cell) return;
    std::string message;
    if (comm_.rank() == 0) {
        const double h = support_radius(scene_);
        const double x = scene_.box.x0 + (static_cast<double>(worst % grid_.domain_columns()) + 0.5) * h;
        const double y = scene_.box.y0 + (static_cast<double>(worst / grid_.domain_columns()) + 0.5) * h;
        char text[256];
        std::snprintf(text, sizeof text,
                      "the initial state puts %u particles in one cell of the kernel's support (near x = %.4g, y = %.4g m; at most "
                      "%u): every step would pair them all; use a spacing nearer h",
                      most, x, y, max_particles_per_cell);
        message = text;
    }
    throw BadInitialState(message);
}

void Simulation::step() {
    if (stopped_) throw std::logic_error("Simulation::step after the run went unstable");
    prepare_neighbours(mass_);
    compute_forces();
    survey_and_keep();
    const auto dt = controller_.choose(limits_);
    if (!dt) fail(Problem::step_collapse);
    integrate(*dt);
    controller_.advance(*dt);
    if (scene_.exclude) exclude_escaped();
    measure_and_check();
    last_step_.dt = *dt;
    last_step_.limits = limits_;
    last_step_.max_speed = motion_.max_speed;
}

void Simulation::prepare_neighbours(double mass, bool balance) {
    {
        auto timer = timers_.time(stage_.exchange_particles);
        const bool cuts_moved = balance && balancer_.check(steps_done(), halo_.owned_count(), global_count_,
                                                           particles_, halo_.owned_slots(), grid_);
        halo_.exchange_particles(particles_, balancer_.blocks(), grid_, cuts_moved || motion_.reach_every_rank);
    }
    {
        auto timer = timers_.time(stage_.bin);
        // Densities and pressures are computed next; accelerations by the forces, but the
        // second-order scheme's prediction reads the step before's.
        // On one rank every slot is owned: what the binning reorders is this step's starting
        // state whole, and it is left in start_, for keep_good_state to take without a copy.
        grid_.bin(particles_, halo_.kept_slots(), state_fields(), bands_.threading(),
                  comm_.size() == 1 ? &start_ : nullptr);
        halo_.plan(particles_.size(), grid_, balancer_.blocks());
    }
    {
        auto timer = timers_.time(stage_.density);
        model_.densities(particles_, grid_, bands_, mass);
    }
    {
        auto timer = timers_.time(stage_.exchange_densities);
        halo_.exchange_field(particles_.rho);
    }
    {
        // Pressure follows from density by the equation of state, so halo copies compute it
        // themselves from the density their owner sent: the same bits as the owner's.
        auto timer = timers_.time(stage_.pressure);
        model_.pressures(particles_, mass, bands_.threading());
    }
}

void Simulation::compute_forces() {
    auto timer = timers_.time(stage_.forces);
    // A wall particle's fluid may lie beyond the halo of a rank whose particles it acts on: the
    // rank that owns its cell has all of it and sends the sums.
    FluidModel::ShareWallSums share;
    if (!wall_cells_.empty()) {
        share = [this](std::vector<double>& sums, std::size_t width) {
            halo_.exchange_cell_values(balancer_.blocks(), wall_cells_, sums, width);
        };
    }
    if (!predict_velocities_) {
        const WallInputs* walls =
            model_.wall_inputs(particles_, particles_.vx.data(), particles_.vy.data(), mass_, share);
        accelerations_.compute(particles_, bands_, model_.pair_inputs(mass_), walls);
        return;
    }
    // Velocities at the whole step, predicted with the step before's acceleration: the viscous
    // force is then second order in dt instead of lagging by half a step. That acceleration is
    // kept aside (for the snapshot) while the forces write this step's.
    previous_ax_.swap(particles_.ax);
    previous_ay_.swap(particles_.ay);
    const std::size_t n = particles_.size();
    particles_.ax.resize(n);
    particles_.ay.resize(n);
    predicted_vx_.resize(n);
    predicted_vy_.resize(n);
    const double half = 0.5 * clock().dt;
    for (std::size_t i = 0; i < n; ++i) {
        predicted_vx_[i] = particles_.vx[i] + half * previous_ax_[i];
        predicted_vy_[i] = particles_.vy[i] + half * previous_ay_[i];
    }
    const WallInputs* walls = model_.wall_inputs(particles_, predicted_vx_.data(), predicted_vy_.data(), mass_, share);
    accelerations_.compute(particles_, bands_, model_.pair_inputs(mass_), predicted_vx_.data(), predicted_vy_.data(),
                           walls);
}

double Simulation::elastic_energy() const {
    return sph::elastic_energy(particles_, halo_.owned_slots(), mass_, scene_, comm_);
}

void Simulation::survey_and_keep() {
    // The state at the start of the step, once its densities and accelerations are known: what
    // the limits need and what tells a blow-up, in one reduction.
    auto timer = timers_.time(stage_.survey);
    const ForceSurvey survey = survey_forces(particles_, halo_.owned_slots(), scene_.params.rho0, comm_, bands_.threading());
    tally_.add(survey, scene_.params.rho0);
    const double rho0 = scene_.params.rho0;
    last_step_.max_density_deviation = std::max(survey.max_density - rho0, rho0 - survey.min_density) / rho0;
    limits_ = step_limits(scene_, motion_.max_speed, survey.max_acceleration);
    const auto problem = guard_.check_forces(survey, steps_done(), motion_.energies, [this] { return elastic_energy(); });
    if (problem) fail(*problem);
    keep_good_state();
}

void Simulation::integrate(double dt) {
    const double kick_dt = controller_.kick(dt);
    const auto* counted = halo_.counted_slots();
    {
        auto timer = timers_.time(stage_.integrate);
        kick(particles_, kick_dt, bands_.threading());
        model_.advance_densities(particles_, dt, bands_.threading());
    }
    {
        auto timer = timers_.time(stage_.walls);
        walls_.before_drift(particles_, tally_.wall_removed, counted, bands_.threading());
    }
    {
        auto timer = timers_.time(stage_.integrate);
        drift(particles_, dt, bands_.threading());
    }
    {
        auto timer = timers_.time(stage_.walls);
        walls_.after_drift(particles_, dt, tally_.wall_removed, counted, bands_.threading());
    }
}

void Simulation::exclude_escaped() {
    // After the walls: what is outside the box now is removed, with its state as it left. A
    // particle that is not finite stays, for the checks to diagnose.
    auto timer = timers_.time(stage_.exclude);
    const Domain& box = scene_.box;
    excluded_.resize(0);
    std::vector<std::uint8_t> gone(particles_.size(), 0);
    std::int64_t count = 0;
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        const double x = particles_.x[k], y = particles_.y[k];
        if (!halo_.owned(k) || !std::isfinite(x + y) || box.contains(x, y)) continue;
        gone[k] = 1;
        ++count;
        for (auto [into, from] : {std::pair{&excluded_.x, &particles_.x}, {&excluded_.y, &particles_.y},
                                  {&excluded_.vx, &particles_.vx}, {&excluded_.vy, &particles_.vy}}) {
            into->push_back((*from)[k]);
        }
        excluded_.id.push_back(particles_.id[k]);
    }
    for (auto* field : {&excluded_.rho, &excluded_.p, &excluded_.ax, &excluded_.ay, &excluded_.rho_offset}) {
        field->assign(excluded_.size(), 0.0);
    }
    std::int64_t total[] = {count};
    comm_.sum_all(total);
    excluded_last_step_ = static_cast<long>(total[0]);
    if (total[0] == 0) return;
    if (count > 0) {
        particles_.remove(gone);
        halo_.drop(gone);
    }
    global_count_ -= static_cast<std::size_t>(total[0]);
    tally_.excluded += total[0];
}

Particles Simulation::gather_excluded() const {
    // The excluded particles' ids are spread over the initial range; a gather of this rank's
    // list as if it were all owned.
    HaloExchange lists(comm_, false);
    lists.own_all(excluded_.size());
    return lists.gather(excluded_, static_cast<std::size_t>(excluded_last_step_), id_range_);
}

void Simulation::measure_and_check() {
    // Before any observer sees the state: nothing non-finite or blown up reaches a file.
    auto timer = timers_.time(stage_.energies);
    const double g = scene_.terms.has(Term::gravity) ? scene_.params.g : 0.0;
    // On one rank there is no exchange to choose, and the survey skips the extent.
    LeavesNeighbourhood reach;
    if (comm_.size() > 1) reach = [this](const ParticleExtent& owned) { return halo_.leaves_neighbourhood(owned, grid_); };
    motion_ = survey_motion(particles_, halo_.owned_slots(), mass_, g, comm_, stop_wanted_, bands_.threading(), reach);
    tally_.add(motion_);
    if (const auto problem = guard_.check_motion(motion_)) fail(*problem);
}

void Simulation::fail(Problem problem) {
    // Collective, on the state that failed; empty on ranks other than 0.
    const FailedState failed{scene_,         motion_.energies, guard_.energy_scale(), guard_.baseline(),
                             controller_.clock(), limits_,     good_};
    std::string message = diagnose(problem, particles_, halo_.owned_slots(), failed, comm_);
    if (good_.kept) restore(good_);
    stopped_ = true;
    instability_ = message;
    throw Unstable(message);
}

}  // namespace sph
