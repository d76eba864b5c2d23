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
      spacing_(particle_spacing(scene)) {
    if (scene.walls == WallMode::dummy_particles) {
        boundary_.emplace(scene.box, spacing_, support_radius(scene), scene.consistent.wall_slip == WallSlip::no_slip);
    }
}

std::optional<double> FluidModel::lattice_mass() const {
    if (model_ == Model::coursework) return std::nullopt;
    return sph::lattice_mass(wendland_, spacing_, rho0_);
}

void FluidModel::densities(Particles& particles, const CellGrid& grid, RowBands& bands, double mass) {
    if (model_ == Model::coursework) {
        compute_density(particles, grid, kernels_, mass, bands);
        return;
    }
    compute_density(particles, grid, wendland_, mass, bands);
    if (boundary_) boundary_->add_to_densities(particles, wendland_, mass);
}

void FluidModel::pressures(Particles& particles, double mass, const Threading& threading) {
    if (model_ == Model::coursework) {
        compute_pressure(particles, k_, rho0_, mass, volume_, threading);
    } else {
        compute_pressure(particles, tait_, mass, volume_, pressure_term_, threading);
    }
}

const WallInputs* FluidModel::wall_inputs(const Particles& particles, const double* vx, const double* vy, double mass) {
    if (!boundary_) return nullptr;
    boundary_->extrapolate(particles, vx, vy, wendland_, tait_, g_, mass);
    walls_.emplace(WallInputs{boundary_->pairs(), boundary_->fields(mass)});
    return &*walls_;
}

}  // namespace sph
