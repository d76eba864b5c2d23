#include "sph/model/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sph/model/consistent_model.hpp"

namespace sph {

StepLimits step_limits(const ModelParams& params, const Terms& terms, double max_speed, double max_acceleration) {
    StepLimits limits;
    const double signal = (terms.has(Term::pressure) ? coursework_wave_speed(params) : 0.0) + max_speed;
    if (signal > 0) limits.acoustic = params.h / signal;
    if (terms.has(Term::viscosity) && params.mu > 0) limits.viscous = params.rho0 * params.h * params.h / params.mu;
    if (max_acceleration > 0) limits.force = std::sqrt(params.h / max_acceleration);
    return limits;
}

StepLimits step_limits(const Scene& scene, double max_speed, double max_acceleration) {
    if (scene.model == Model::coursework) return step_limits(scene.params, scene.terms, max_speed, max_acceleration);
    const ModelParams& params = scene.params;
    // The length of the mapped ratio at most: a wider kernel is not given larger steps than the
    // stability map measured at the same spacing (docs/stability.md covers 1.3 alone).
    const double length = std::min(smoothing_length(scene), smoothing_per_spacing * particle_spacing(scene));
    StepLimits limits;
    const double signal = (scene.terms.has(Term::pressure) ? resolved_sound_speed(scene) : 0.0) + max_speed;
    if (signal > 0) limits.acoustic = length / signal;
    if (scene.terms.has(Term::viscosity) && params.mu > 0) limits.viscous = params.rho0 * length * length / params.mu;
    if (max_acceleration > 0) limits.force = std::sqrt(length / max_acceleration);
    return limits;
}

double stable_step(const StepLimits& limits, const StabilityCoefficients& coefficients, int* binding) {
    double best = no_limit;
    for (int which = 0; which < limit_count; ++which) {
        const double bound = coefficients.of(which) * limit_of(limits, which);
        if (bound < best) {
            best = bound;
            if (binding) *binding = which;
        }
    }
    return best;
}

double reference_speed(const Scene& scene) {
    const ModelParams& params = scene.params;
    const double c = scene.model == Model::consistent ? resolved_sound_speed(scene) : std::sqrt(params.k);
    const double sound = scene.terms.has(Term::pressure) ? c : 0.0;
    const double fall = scene.terms.has(Term::gravity) ? std::sqrt(2.0 * std::abs(params.g) * scene.box.height()) : 0.0;
    const double thrown = std::hypot(scene.particles.velocity[0], scene.particles.velocity[1]);
    return std::max({sound, fall, thrown, 1.0});
}

void StepRecord::add(double dt, const StepLimits& limits, int binding) {
    const auto note = [](Range& range, double value) {
        range.min = std::min(range.min, value);
        range.max = std::max(range.max, value);
        range.sum += value;
        ++range.count;
    };
    note(dt_, dt);
    for (int which = 0; which < limit_count; ++which) {
        const double limit = limit_of(limits, which);
        if (limit == no_limit) continue;
        note(limits_[which], limit);
        largest_number_[which] = std::max(largest_number_[which], dt / limit);
    }
    if (binding >= 0) ++binding_[binding];
    ++steps_;
}

std::string LimitExcess::message(const StabilityCoefficients& coefficients) const {
    char text[400];
    std::snprintf(text, sizeof text,
                  "warning: in step %ld (from t = %.6g s) dt = %.3g s exceeds the %s stability bound %.3g s "
                  "(%.3g x the %s limit); the run may go unstable: try --dt %.2g or --dt-mode adaptive",
                  step, time, dt, limit_names[limit], bound, coefficients.of(limit), limit_names[limit],
                  0.9 * bound);
    return text;
}

}  // namespace sph
