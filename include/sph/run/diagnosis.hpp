#pragma once
// The one line that says why a run stopped: which particle, which quantity, the bound it broke,
// what the step was against the stability limits, a step that would be stable, and the state the
// run stopped with.

#include <string>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/parallel/comm.hpp"
#include "sph/run/snapshot.hpp"
#include "sph/run/stability_guard.hpp"

namespace sph {

/// What the diagnosis reads of the run besides the failing state's particles.
struct FailedState {
    const Scene& scene;
    Energies energies;       ///< of the failing state
    double energy_scale;     ///< StabilityGuard::energy_scale
    EnergyBaseline baseline;
    StepClock clock;         ///< of the failing state
    StepLimits limits;       ///< of the step that led to it, when no good state was kept
    const Snapshot& last_good;
};

/// The diagnosis of `problem` on rank 0, "" on the others. `owned` marks the slots of
/// `particles` that count. Collective: the worst particle of each rank is gathered.
std::string diagnose(Problem problem, const Particles& particles, const std::vector<std::uint8_t>& owned,
                     const FailedState& state, Comm& comm);

/// What is wrong with the initial state (rank 0; "" on the others), which no step made. Collective.
std::string describe_initial_problem(Problem problem, const Particles& particles, const std::vector<std::uint8_t>& owned,
                                     const FailedState& state, Comm& comm);

}  // namespace sph
