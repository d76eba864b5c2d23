#include "sph/simulation.hpp"

#include "sph/initial_conditions.hpp"

namespace sph {

Simulation::Simulation(const Scene& scene, Comm& comm)
    : scene_(scene),
      comm_(comm),
      kernels_(scene.params.h),
      grid_(scene.params.h),
      accelerations_(scene.params, scene.terms),
      walls_{scene.walls, scene.params.h, scene.params.e},
      total_steps_(step_count(scene.params)) {
    stage_.bin = timers_.add("bin");
    stage_.density = timers_.add("density");
    stage_.pressure = timers_.add("pressure");
    stage_.forces = timers_.add("forces");
    stage_.integrate = timers_.add("integrate");
    stage_.walls = timers_.add("walls");
    stage_.energies = timers_.add("energies");

    const auto positions = initial_positions(scene_);
    // Every rank generates the same set; this rank keeps all of it until decomposition owns a share.
    particles_.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        particles_.id[i] = static_cast<std::int64_t>(i);
        particles_.x[i] = positions[i][0];
        particles_.y[i] = positions[i][1];
        particles_.vx[i] = scene_.particles.velocity[0];
        particles_.vy[i] = scene_.particles.velocity[1];
    }
    global_count_ = positions.size();

    // Mass rescaling: densities with m = 1, then m = N rho0 / sum rho, summed exactly so that the
    // result does not depend on the order of the terms or the number of ranks.
    bin_and_density(1.0);
    ExactSum density_sum;
    for (const double rho : particles_.rho) density_sum.add(rho);
    comm_.sum_all(density_sum);
    mass_ = static_cast<double>(global_count_) * scene_.params.rho0 / density_sum.value();
    bin_and_density(mass_);
    energies_ = measure_energies();
}

void Simulation::bin_and_density(double mass) {
    {
        auto timer = timers_.time(stage_.bin);
        grid_.bin(particles_);
    }
    {
        auto timer = timers_.time(stage_.density);
        compute_density(particles_, grid_, kernels_, mass);
    }
    {
        auto timer = timers_.time(stage_.pressure);
        compute_pressure(particles_, scene_.params.k, scene_.params.rho0, mass, volume_);
    }
}

void Simulation::step() {
    const double dt = scene_.params.dt;
    // The first step only uses dt / 2 for the velocity, so that velocities live at half steps.
    const double kick_dt = steps_done_ == 0 ? 0.5 * dt : dt;
    bin_and_density(mass_);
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

Energies Simulation::measure_energies() {
    ExactSum speed_squared, height;
    const std::size_t n = particles_.size();
    for (std::size_t i = 0; i < n; ++i) {
        speed_squared.add(particles_.vx[i] * particles_.vx[i] + particles_.vy[i] * particles_.vy[i]);
        height.add(particles_.y[i]);
    }
    comm_.sum_all(speed_squared);
    comm_.sum_all(height);
    const double g = scene_.terms.gravity ? scene_.params.g : 0.0;
    Energies energies;
    energies.kinetic = 0.5 * mass_ * speed_squared.value();
    energies.potential = mass_ * g * height.value();
    energies.total = energies.kinetic + energies.potential;
    return energies;
}

}  // namespace sph
