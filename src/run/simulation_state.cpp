// The states a simulation keeps and continues from: the last good state of every step, which an
// unstable step falls back to, and the whole state a checkpoint holds, which resumes on any
// number of ranks.
#include "sph/run/simulation.hpp"

namespace sph {

void Simulation::keep_good_state() {
    // The state at the start of this step passed the survey: keep it, owned particles only.
    if (comm_.size() == 1) {
        // The binning left this state in start_, in the order it had before (the accelerations
        // there are the step before's, as the second-order scheme keeps them): the kept state
        // takes its arrays, and gives start_ its own to be overwritten.
        good_.particles.swap_fields(start_, state_fields());
    } else {
        copy_owned(particles_, halo_.owned_slots(), halo_.owned_count(), predict_velocities_ ? &previous_ax_ : nullptr,
                   predict_velocities_ ? &previous_ay_ : nullptr,
                   carries_density(scene_) ? &particles_.rho_offset : nullptr, good_.particles);
    }
    good_.particle_count = global_count_;
    good_.mass = mass_;
    good_.stepping = controller_.state();
    good_.motion = motion_;
    good_.limits = limits_;
    good_.tally = tally_;
    good_.baseline = guard_.baseline();
    good_.kept = true;
}

void Simulation::restore(const Snapshot& state) {
    particles_ = state.particles;
    if (!predict_velocities_) {
        // Not kept: the coursework step computes them before any use. Zeros, not garbage.
        particles_.ax.assign(particles_.size(), 0.0);
        particles_.ay.assign(particles_.size(), 0.0);
    }
    halo_.own_all(particles_.size());
    global_count_ = state.particle_count;
    mass_ = state.mass;
    // Densities and pressures follow from the positions: computed again, to the same bits, rather
    // than copied at every step (the outputs of the restored state show them).
    prepare_neighbours(mass_, /*balance=*/false);
    controller_.restore(state.stepping);
    motion_ = state.motion;
    limits_ = state.limits;
    tally_ = state.tally;
    guard_.restore(state.baseline);
    stopped_ = false;
    instability_.clear();
}

Snapshot Simulation::whole_state() const {
    Snapshot whole;
    whole.particles = halo_.gather(particles_, global_count_, id_range_, /*with_state=*/true);
    whole.particle_count = global_count_;
    whole.mass = mass_;
    whole.stepping = controller_.state();
    whole.motion = motion_;
    whole.motion.stop_requested = false;
    whole.limits = limits_;
    whole.tally = tally_.summed(comm_);
    whole.baseline = guard_.baseline();
    whole.kept = true;
    return whole;
}

void Simulation::resume(const Snapshot& whole) {
    // A round-robin share of the set, as at the start; the first exchange sends each particle
    // to the owner of its cell. Binning orders every cell by id, so how the set was shared
    // among the ranks of the run that kept it does not reach the bits.
    const auto ranks = static_cast<std::size_t>(comm_.size());
    Snapshot mine;
    Particles& share = mine.particles;
    const Particles& all = whole.particles;
    for (std::size_t k = static_cast<std::size_t>(comm_.rank()); k < all.size(); k += ranks) {
        share.x.push_back(all.x[k]);
        share.y.push_back(all.y[k]);
        share.vx.push_back(all.vx[k]);
        share.vy.push_back(all.vy[k]);
        share.id.push_back(all.id[k]);
        share.ax.push_back(predict_velocities_ ? all.ax[k] : 0.0);
        share.ay.push_back(predict_velocities_ ? all.ay[k] : 0.0);
        share.rho_offset.push_back(all.rho_offset[k]);
    }
    share.rho.assign(share.size(), 0.0);
    share.p.assign(share.size(), 0.0);
    mine.particle_count = all.size();
    mine.mass = whole.mass;
    mine.stepping = whole.stepping;
    mine.motion = whole.motion;
    mine.limits = whole.limits;
    mine.tally = whole.tally.share(comm_.rank());
    mine.baseline = whole.baseline;
    mine.kept = true;
    halo_.own_all(share.size());
    balancer_.place(share, halo_.owned_slots(), grid_);
    restore(mine);
    good_ = std::move(mine);
    stop_wanted_ = false;
}

}  // namespace sph
