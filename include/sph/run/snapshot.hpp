#pragma once
// A run's state at the start of a step, whole: what the step needs to continue from it (the
// outputs of that state also need its densities, which follow from it). The simulation keeps one
// at every step and falls back to it when a step goes unstable; a checkpoint is this object on
// disk.

#include <cstdint>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/model/time_step.hpp"
#include "sph/run/run_tally.hpp"
#include "sph/run/stability_guard.hpp"
#include "sph/run/step_controller.hpp"

namespace sph {

struct Snapshot {
    /// This rank's owned particles, in any order: positions, velocities, ids and, in the
    /// second-order scheme, the step before's accelerations, which its viscous prediction needs;
    /// with continuity density, the densities' own parts (rho_offset). The other arrays are not
    /// kept and may have any size: densities and pressures follow from those, and
    /// Simulation::restore computes them again, to the same bits.
    Particles particles;
    std::size_t particle_count = 0;  ///< over every rank (fewer than at the start after exclusions)
    double mass = 0.0;             ///< [kg per m of depth]
    StepController::State stepping;
    MotionSurvey motion;           ///< the state's energies and largest speed (the next acoustic limit)
    StepLimits limits;             ///< the limits of the step that starts from this state
    RunTally tally;
    EnergyBaseline baseline;
    bool kept = false;             ///< false until a state was kept
};

/// Copies the positions, velocities and ids of the slots `owned` marks in `from` into `into`,
/// reusing its memory, with the accelerations (ax, ay) and the density offsets when given (the
/// slots of `from`); the other arrays of `into` are only sized, not written.
void copy_owned(const Particles& from, const std::vector<std::uint8_t>& owned, std::size_t owned_count,
                const std::vector<double>* ax, const std::vector<double>* ay, const std::vector<double>* rho_offset,
                Particles& into);

}  // namespace sph
