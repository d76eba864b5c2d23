#include "sph/run/step_controller.hpp"

#include <algorithm>

namespace sph {

StepController::StepController(const Scene& scene)
    : coefficients_(stability_coefficients_of(scene.model)),
      mode_(scene.stepping.mode),
      interval_(scene.params.dt),
      most_(scene.stepping.dt_max > 0 ? std::min(scene.stepping.dt_max, scene.params.dt) : scene.params.dt),
      total_outputs_(step_count(scene.params)) {}

std::optional<double> StepController::choose(const StepLimits& limits) {
    StepClock& clock = state_.clock;
    if (mode_ == DtMode::fixed) {
        if (state_.first_excess.step < 0) {
            int limit = 0;
            const double bound = stable_step(limits, coefficients_, &limit);
            if (interval_ > bound) state_.first_excess = {clock.steps + 1, clock.time, interval_, bound, limit};
        }
        state_.record.add(interval_, limits, -1);
        clock.at_output = true;
        return interval_;
    }
    int binding = -1;
    double dt = stable_step(limits, coefficients_, &binding);
    const double stable = dt;
    if (dt >= most_) {
        dt = most_;
        binding = -1;
    }
    // A step a million times shorter than the output interval means the limits ran away.
    if (!(dt >= 1e-6 * interval_)) return std::nullopt;
    // Land on the next output time exactly; split the rest evenly rather than leave a sliver. A
    // whole interval from an output time is taken as it is, so that where no limit binds the steps
    // are those of fixed mode, to the bit (the difference of two output times may round either way).
    const double remaining = static_cast<double>(clock.outputs + 1) * interval_ - clock.time;
    const bool whole_interval = clock.at_output && dt == interval_;
    clock.at_output = whole_interval || dt >= remaining * (1.0 - 1e-12);
    if (whole_interval) {
        dt = interval_;
    } else if (clock.at_output) {
        dt = remaining;
    } else if (2.0 * dt > remaining) {
        dt = 0.5 * remaining;
    }
    // A step shortened to land on an output time was not set by its limit.
    if (dt < stable) binding = -1;
    state_.record.add(dt, limits, binding);
    return dt;
}

void StepController::advance(double dt) {
    StepClock& clock = state_.clock;
    clock.dt = dt;
    ++clock.steps;
    if (mode_ == DtMode::fixed) {
        clock.outputs = clock.steps;
        clock.time = static_cast<double>(clock.steps) * interval_;
    } else if (clock.at_output) {
        ++clock.outputs;
        clock.time = static_cast<double>(clock.outputs) * interval_;
    } else {
        clock.time += dt;
    }
}

}  // namespace sph
