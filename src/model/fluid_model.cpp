#include "sph/model/fluid_model.hpp"

#include "sph/model/density.hpp"

namespace sph {

FluidModel::FluidModel(const Scene& scene)
    : model_(scene.model),
      k_(scene.params.k),
      rho0_(scene.params.rho0),
      g_(scene.terms.has(Term::gravity) ? scene.params.g : 0.0),
      kernels_(scene.params.h),
      wendland_(support_radius(scene)),
      tait_(tait_equation_of(scene)),
      spacing_(particle_spacing(scene)),
      carries_density_(carries_density(scene)),
      diffuses_(diffuses_density(scene)) {
    if (scene.walls == WallMode::dummy_particles) {
        boundary_.emplace(boundary_particles_of(scene));
    }
}

std::optional<double> FluidModel::lattice_mass() const {
    if (model_ == Model::coursework) return std::nullopt;
    if (carries_density_) return gradient_lattice_mass(wendland_, spacing_, rho0_);
    return sph::lattice_mass(wendland_, spacing_, rho0_);
}

void FluidModel::densities(Particles& particles, const CellGrid& grid, RowBands& bands, double mass) {
    if (model_ == Model::coursework) {
        compute_density(particles, grid, kernels_, mass, bands);
        return;
    }
    compute_density(particles, grid, wendland_, mass, bands);
    if (boundary_) boundary_->add_to_densities(particles, wendland_, mass);
    if (!carries_density_) return;
    // The continuity equation's density, integrated along the step's straight paths: its
    // convective rate sum_j m v_ij . grad_i W is the time derivative of the kernel sum, so the kernel
    // sum at the new positions has all of it, exactly; a particle's own part changes only by the
    // diffusion (advance_densities).
    for_shares_of(particles.size(), bands.threading(), [&particles](std::size_t begin, std::size_t end) {
        double* __restrict rho = particles.rho.data();
        const double* __restrict offset = particles.rho_offset.data();
        for (std::size_t i = begin; i < end; ++i) rho[i] += offset[i];
    });
}

void FluidModel::start_densities(Particles& particles, const std::vector<double>& by_id) const {
    if (!carries_density_) return;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const double start = by_id[static_cast<std::size_t>(particles.id[i])];
        particles.rho_offset[i] = start - particles.rho[i];
        particles.rho[i] = start;
    }
}

void FluidModel::advance_densities(Particles& particles, double dt, const Threading& threading) const {
    if (!diffuses_) return;
    for_shares_of(particles.size(), threading, [&](std::size_t begin, std::size_t end) {
        double* __restrict offset = particles.rho_offset.data();
        const double* __restrict rate = density_rate_.data();
        for (std::size_t i = begin; i < end; ++i) offset[i] += rate[i] * dt;
    });
}

void FluidModel::pressures(Particles& particles, double mass, const Threading& threading) {
    if (model_ == Model::coursework) {
        compute_pressure(particles, k_, rho0_, mass, volume_, threading);
    } else {
        compute_pressure(particles, tait_, mass, volume_, pressure_term_, threading);
    }
    if (diffuses_) density_rate_.resize(particles.size());
}

const WallInputs* FluidModel::wall_inputs(const Particles& particles, const double* vx, const double* vy, double mass,
                                          const ShareWallSums& share) {
    if (!boundary_) return nullptr;
    boundary_->sum_fluid(particles, vx, vy, wendland_, g_);
    if (share) share(boundary_->fluid_sums(), BoundaryParticles::sum_width);
    boundary_->set_fields(tait_, mass);
    walls_.emplace(WallInputs{boundary_->pairs(), boundary_->fields(mass)});
    return &*walls_;
}

}  // namespace sph
