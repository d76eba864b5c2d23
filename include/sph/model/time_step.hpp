#pragma once
// The explicit stability limits of the time step (model.md, "Stability facts"), the thresholds
// that tell a run that went unstable, and the record of both over a run. The coefficients and
// thresholds come from the stability map (`sph-study stability-map`, docs/stability.md).

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "sph/data/scene.hpp"

namespace sph {

constexpr double no_limit = std::numeric_limits<double>::infinity();

/// The limits [s], each without its coefficient; no_limit where nothing sets one (no viscosity,
/// no acceleration, no pressure and no motion). Every table lists them in this order.
struct StepLimits {
    double acoustic = no_limit;  ///< h / (c + |v|max), c the model's wave speed
    double viscous = no_limit;   ///< rho0 h^2 / mu
    double force = no_limit;     ///< sqrt(h / |a|max)
};
constexpr int limit_count = 3;
constexpr std::array<const char*, limit_count> limit_names = {"acoustic", "viscous", "force"};
inline double limit_of(const StepLimits& limits, int which) {
    return which == 0 ? limits.acoustic : which == 1 ? limits.viscous : limits.force;
}

/// The dt / limit each limit allows, chosen from the stability map (docs/stability.md): the bound
/// they set together stays at least 1.5 times below every first unstable run of its maps, at every
/// h (the map's summary checks it). The force limit keeps the customary 0.25.
struct StabilityCoefficients {
    std::array<double, limit_count> values;
    double of(int limit) const { return values[static_cast<std::size_t>(limit)]; }
};
constexpr StabilityCoefficients stability_coefficients{{0.5, 0.15, 0.25}};
/// The consistent model's, on its own scales (step_limits), from its own map. Its first unstable
/// runs came at Courant numbers on the smoothing length of 1.8 to 2.6, so the field's usual 0.2
/// (Monaghan 1992, section 10) is ten times more cautious than needed; the viscous limit at
/// 0.3 l^2 / nu, where Morris, Fox & Zhu (1997, eq. 13) take 0.125.
constexpr StabilityCoefficients consistent_stability_coefficients{{1.0, 0.15, 0.25}};
inline const StabilityCoefficients& stability_coefficients_of(Model model) {
    return model == Model::consistent ? consistent_stability_coefficients : stability_coefficients;
}

/// The speed at which the coursework model's pressure waves travel [m/s]: sqrt(k h / 2), not sqrt(k),
/// because its pressure force is about (h/2)(-grad p) (model.md, "Stability facts").
inline double coursework_wave_speed(const ModelParams& params) { return std::sqrt(params.k * params.h / 2); }

/// The coursework model's limits: with c its wave speed and the kernel radius h.
StepLimits step_limits(const ModelParams& params, const Terms& terms, double max_speed, double max_acceleration);
/// The scene's model's limits: the coursework's, or the consistent model's with its speed of sound
/// c0 (resolved_sound_speed), the smoothing length l in place of h and mu / rho0 as nu.
StepLimits step_limits(const Scene& scene, double max_speed, double max_acceleration);

/// The largest step the limits allow, the model's coefficients applied; `binding` gets which limit sets it.
double stable_step(const StepLimits& limits, const StabilityCoefficients& coefficients = stability_coefficients,
                   int* binding = nullptr);

/// The speed [m/s] against which "far beyond the sound speed" is judged: the sound speed, but no
/// less than the speed of a fall across the whole box, the speed the particles start with, or
/// 1 m/s, so that a soft fluid or a thrown one still has a fair scale.
double reference_speed(const Scene& scene);

/// What the limits did over a run: the range of each and the largest dt / limit reached.
class StepRecord {
public:
    void add(double dt, const StepLimits& limits, int binding);

    struct Range {
        double min = no_limit, max = 0.0, sum = 0.0;
        long count = 0;  ///< steps at which the limit applied
        double mean() const { return count > 0 ? sum / static_cast<double>(count) : 0.0; }
    };
    const Range& limit_range(int which) const { return limits_[which]; }
    const Range& dt_range() const { return dt_; }
    /// Largest dt / limit over the run, per limit (0 when the limit never applied).
    double largest_number(int which) const { return largest_number_[which]; }
    /// Steps at which each limit set the adaptive step.
    long binding_steps(int which) const { return binding_[which]; }
    long steps() const { return steps_; }

    /// Calls `field` on every member, double& or long&, always in the same order: how a
    /// checkpoint writes the record and reads it back.
    template <typename Field>
    void for_each_field(Field&& field) {
        const auto range = [&field](Range& r) {
            field(r.min);
            field(r.max);
            field(r.sum);
            field(r.count);
        };
        for (Range& r : limits_) range(r);
        range(dt_);
        for (double& number : largest_number_) field(number);
        for (long& steps : binding_) field(steps);
        field(steps_);
    }

private:
    Range limits_[limit_count], dt_;
    double largest_number_[limit_count] = {};
    long binding_[limit_count] = {};
    long steps_ = 0;
};

/// The first step of a fixed-dt run at which dt exceeded a stability bound, for the warning.
struct LimitExcess {
    long step = -1;  ///< the step's number, from 1; -1: never
    double time = 0.0, dt = 0.0, bound = 0.0;
    int limit = 0;
    std::string message(const StabilityCoefficients& coefficients = stability_coefficients) const;
};

}  // namespace sph
