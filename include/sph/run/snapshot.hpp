#pragma once
// A run's state at the start of a step, whole: what the step needs to continue from it and what
// the outputs of that state show. The simulation keeps one at every step and falls back to it when
// a step goes unstable; a checkpoint is this object on disk.

#include <cstdint>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/model/time_step.hpp"
#include "sph/run/run_tally.hpp"
#include "sph/run/stability_guard.hpp"
#include "sph/run/step_controller.hpp"

namespace sph {

struct Snapshot {
    /// This rank's owned particles, in any order, with their densities and pressures. Their
    /// accelerations are those of the step before, which the second-order scheme's viscous
    /// prediction needs; the coursework scheme does not read them and does not keep them.
    Particles particles;
    double mass = 0.0;             ///< [kg per m of depth]
    StepController::State stepping;
    MotionSurvey motion;           ///< the state's energies and largest speed (the next acoustic limit)
    StepLimits limits;             ///< the limits of the step that starts from this state
    RunTally tally;
    EnergyBaseline baseline;
    bool kept = false;             ///< false until a state was kept
};

/// Copies the slots `owned` marks (all when null) of `from` into `into`, reusing its memory, with
/// the accelerations (ax, ay) when given (the slots of `from`); without them into's accelerations
/// are only sized, not written.
void copy_owned(const Particles& from, const std::vector<std::uint8_t>* owned, std::size_t owned_count,
                const std::vector<double>* ax, const std::vector<double>* ay, Particles& into);

}  // namespace sph
