#pragma once
// Watches every state for a run that went unstable. Two surveys measure the state, each ending in
// one reduction so that every rank has the same values and takes the same decisions: the one at
// the end of a step (energies, largest speed, non-finite motion) and the one after the next
// step's forces (largest acceleration, density range, non-finite densities or accelerations).
// The guard judges them and names the problem; diagnosis.hpp turns that into words.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/data/thread_shares.hpp"
#include "sph/parallel/comm.hpp"

namespace sph {

struct Energies {
    double kinetic = 0.0;    ///< E_k = 1/2 m sum |v|^2 [J per m of depth]
    double potential = 0.0;  ///< E_p = m g sum y
    double total = 0.0;      ///< E_k + E_p
};

/// The end-of-step survey: the energies of the owned particles and the motion's extremes.
struct MotionSurvey {
    Energies energies;
    double max_speed = 0.0;   ///< [m/s]
    bool non_finite = false;  ///< a position or velocity is not finite
    /// A rank was asked to stop the run (a signal): carried by the survey's reduction, so that
    /// every rank learns it after the same step at no extra cost.
    bool stop_requested = false;
    /// Some rank holds a particle that the next exchange cannot deliver through the blocks
    /// around it alone (HaloExchange::leaves_neighbourhood): that exchange reaches every rank.
    bool reach_every_rank = false;
};

/// The survey after the forces.
struct ForceSurvey {
    double max_acceleration = 0.0;                                                    ///< [m/s^2]
    double max_density = 0.0, min_density = std::numeric_limits<double>::infinity();  ///< [kg/m^3]
    bool non_finite = false;  ///< a density or acceleration is not finite
    /// This rank's sum of |rho - rho0| / rho0 in whole units of 2^-30 (each at most 64), for the
    /// run's tally: integers, so exact in any order.
    std::int64_t deviation_units = 0;
};

/// Given the extent of this rank's owned particles: whether the next exchange must reach beyond
/// the blocks around this rank's.
using LeavesNeighbourhood = std::function<bool(const ParticleExtent& owned)>;

/// Collective. `owned` marks the slots that count; `g` is 0 when the scene has no gravity;
/// `stop_requested`: this rank's wish to stop, or-ed over the ranks into the survey's; `threading`:
/// how many threads may share the work (thread_shares.hpp), with the same result;
/// `leaves_neighbourhood` (none: never) or-ed over the ranks into reach_every_rank.
MotionSurvey survey_motion(const Particles& particles, const std::vector<std::uint8_t>& owned, double mass, double g,
                           Comm& comm, bool stop_requested = false, const Threading& threading = {},
                           const LeavesNeighbourhood& leaves_neighbourhood = {});
ForceSurvey survey_forces(const Particles& particles, const std::vector<std::uint8_t>& owned, double rho0, Comm& comm,
                          const Threading& threading = {});

/// The energy p = k (rho - rho0) stores by compression, m k sum (ln(rho / rho0) + rho0 / rho - 1)
/// [J per m of depth], which E_k + E_p do not count; 0 without pressure. Collective.
double elastic_energy(const Particles& particles, const std::vector<std::uint8_t>& owned, double mass,
                      const Scene& scene, Comm& comm);

/// What is wrong with a state.
enum class Problem { non_finite, speed, energy, density, step_collapse };

/// E_k + E_p and the elastic energy of the state after the first step, which the energy check
/// starts from: the first step's walls may move particles started beyond the wall lines (and so
/// change E_p and pack them).
struct EnergyBaseline {
    double total = 0.0, elastic = 0.0;
    bool set = false;
};

class StabilityGuard {
public:
    /// `energy_scale`: the energy the run can set in motion [J per m of depth].
    StabilityGuard(const Scene& scene, double energy_scale);

    /// The end-of-step checks, before any observer sees the state: non-finite motion, a speed
    /// beyond blow-up-speed times the reference speed, E_k + E_p grown beyond the baseline plus its
    /// elastic energy by more than blow-up-energy of the energy scale.
    std::optional<Problem> check_motion(const MotionSurvey& survey) const;
    /// The checks after the forces of the step that starts after `steps_done` steps: non-finite
    /// densities or accelerations, a density beyond blow-up-density times rho0. After the first
    /// step, sets the baseline from `energies` and `elastic` (called, collectively, only then).
    template <typename Elastic>
    std::optional<Problem> check_forces(const ForceSurvey& survey, long steps_done, const Energies& energies,
                                        Elastic&& elastic) {
        if (survey.non_finite) return Problem::non_finite;
        if (steps_done == 1) baseline_ = {energies.total, elastic(), true};
        if (survey.max_density > blow_up_density_) return Problem::density;
        return std::nullopt;
    }

    double energy_scale() const { return energy_scale_; }
    const EnergyBaseline& baseline() const { return baseline_; }
    void restore(const EnergyBaseline& baseline) { baseline_ = baseline; }

private:
    double speed_limit_;      ///< [m/s]
    double blow_up_density_;  ///< [kg/m^3]
    double blow_up_energy_;   ///< a fraction of the energy scale
    double energy_scale_;
    EnergyBaseline baseline_;
};

}  // namespace sph
