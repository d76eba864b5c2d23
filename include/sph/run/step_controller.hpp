#pragma once
// How long each step is and where the run is in time. In fixed mode every step is dt (model.md);
// in adaptive mode a step is the smallest stability bound, never above dt-max, and dt is the
// output interval: steps shorten to land on every t = n dt exactly, and where no limit binds they
// are the fixed steps, to the bit.

#include <optional>

#include "sph/data/scene.hpp"
#include "sph/model/time_step.hpp"

namespace sph {

/// Where a run is.
struct StepClock {
    long steps = 0;    ///< steps taken
    long outputs = 0;  ///< output times t = n dt reached (n = 1, 2, ...); every step in fixed mode
    double time = 0.0;  ///< [s]
    double dt = 0.0;    ///< the last step's length [s]
    bool at_output = true;  ///< whether the last step ended at an output time (always, in fixed mode)
};

class StepController {
public:
    explicit StepController(const Scene& scene);

    /// The controller's whole state: kept with a good state and put back with it.
    struct State {
        StepClock clock;
        StepRecord record;          ///< the limits over the run
        LimitExcess first_excess;   ///< fixed mode: the first step whose dt exceeded a bound
    };

    /// The length [s] of the step that starts now, from the limits of its starting state; records
    /// them. Nothing (and no change) when the adaptive step collapsed below a millionth of dt.
    std::optional<double> choose(const StepLimits& limits);
    /// The velocity update of leap-frog for a step of `dt` [s]: half of it on the first step, then
    /// half of the previous step and half of this one (just dt when steps are equal).
    double kick(double dt) const { return state_.clock.steps == 0 ? 0.5 * dt : 0.5 * (state_.clock.dt + dt); }
    /// After a step of `dt` [s].
    void advance(double dt);

    bool finished() const { return state_.clock.outputs >= total_outputs_; }
    const StepClock& clock() const { return state_.clock; }
    const State& state() const { return state_; }
    void restore(const State& state) { state_ = state; }

private:
    StabilityCoefficients coefficients_;
    DtMode mode_;
    double interval_;  ///< dt: the fixed step, or the output interval [s]
    double most_;      ///< the largest adaptive step [s]
    long total_outputs_;
    State state_;
};

}  // namespace sph
