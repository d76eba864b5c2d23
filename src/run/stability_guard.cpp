#include "sph/run/stability_guard.hpp"

#include "sph/model/consistent_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/data/exact_sum.hpp"
#include "sph/data/thread_shares.hpp"
#include "sph/model/time_step.hpp"

namespace sph {

namespace {

// One share's part of survey_motion.
struct MotionPart {
    ExactSum speed_squared, height;
    double fastest2 = 0.0;
    ParticleExtent extent;
    bool non_finite = false;
};

// `WithExtent`: also the extent of the particles, which only a run on several ranks asks for.
template <bool WithExtent>
MotionPart survey_motion_of(const Particles& particles, const std::uint8_t* is_owned, std::size_t begin,
                            std::size_t end) {
    ExactSumBins speed_squared_bins, height_bins;
    MotionPart part;
    // Plain pointers: read through the vectors, every field's address was loaded again after each
    // store into the bins. The maximum and the flag in locals, for the same reason: in `part`
    // (the caller's memory) every particle's update waited for the one before to be stored.
    const double *x = particles.x.data(), *y = particles.y.data(), *vx = particles.vx.data(), *vy = particles.vy.data();
    double fastest2 = part.fastest2;
    bool non_finite = false;
    ParticleExtent extent;
    for (std::size_t batch = begin; batch < end; batch += ExactSumBins::batch_size) {
        const std::size_t batch_end = std::min(end, batch + ExactSumBins::batch_size);
        for (std::size_t i = batch; i < batch_end; ++i) {
            if (!is_owned[i]) continue;
            const double speed2 = vx[i] * vx[i] + vy[i] * vy[i];
            speed_squared_bins.add_to_batch(speed2);
            height_bins.add_to_batch(y[i]);
            fastest2 = std::max(fastest2, speed2);
            non_finite |= !std::isfinite(x[i] + y[i] + speed2);
            if constexpr (WithExtent) extent.include(x[i], y[i]);
        }
        speed_squared_bins.end_batch();
        height_bins.end_batch();
    }
    part.fastest2 = fastest2;
    part.non_finite = non_finite;
    part.extent = extent;
    part.speed_squared = speed_squared_bins.sum();
    part.height = height_bins.sum();
    return part;
}

}  // namespace

MotionSurvey survey_motion(const Particles& particles, const std::vector<std::uint8_t>& owned, double mass, double g,
                           Comm& comm, bool stop_requested, const Threading& threading,
                           const LeavesNeighbourhood& leaves_neighbourhood) {
    // Exact sums and maxima: the shares' parts merge to the same bits in any grouping.
    const EvenShares shares(particles.size(), threading);
    std::vector<MotionPart> parts(shares.count);
    run_shares(shares.count, [&](std::size_t s) {
        parts[s] = leaves_neighbourhood
                       ? survey_motion_of<true>(particles, owned.data(), shares.begin(s), shares.end(s))
                       : survey_motion_of<false>(particles, owned.data(), shares.begin(s), shares.end(s));
    });
    MotionPart all = parts[0];
    for (std::size_t s = 1; s < parts.size(); ++s) {
        all.speed_squared.merge(parts[s].speed_squared);
        all.height.merge(parts[s].height);
        all.fastest2 = std::max(all.fastest2, parts[s].fastest2);
        all.non_finite |= parts[s].non_finite;
        all.extent.include(parts[s].extent);
    }
    sum_all(comm, {&all.speed_squared, &all.height});
    // A position that is not finite stops the run before any exchange: no reach to judge.
    const bool leaves = leaves_neighbourhood && !all.non_finite && leaves_neighbourhood(all.extent);
    double reduced[] = {all.fastest2, all.non_finite ? 1.0 : 0.0, stop_requested ? 1.0 : 0.0, leaves ? 1.0 : 0.0};
    comm.max_all(reduced);
    MotionSurvey survey;
    survey.stop_requested = reduced[2] != 0.0;
    survey.reach_every_rank = reduced[3] != 0.0;
    survey.max_speed = std::sqrt(reduced[0]);
    survey.non_finite = reduced[1] != 0.0 || !std::isfinite(reduced[0]);
    survey.energies.kinetic = 0.5 * mass * all.speed_squared.value();
    survey.energies.potential = mass * g * all.height.value();
    survey.energies.total = survey.energies.kinetic + survey.energies.potential;
    return survey;
}

namespace {

ForceSurvey survey_forces_of(const Particles& p, const std::uint8_t* owned, double rho0, std::size_t begin,
                             std::size_t end) {
    // Locals, not the fields of `survey` (the caller's memory, where each particle's update would
    // wait for the one before to be stored); plain pointers, which a store cannot move.
    ForceSurvey survey;
    const double *ax = p.ax.data(), *ay = p.ay.data(), *rho = p.rho.data();
    double max_acceleration2 = 0.0, max_density = survey.max_density, min_density = survey.min_density;
    std::int64_t deviation_units = 0;
    bool non_finite = false;
    for (std::size_t i = begin; i < end; ++i) {
        if (!owned[i]) continue;
        const double acceleration2 = ax[i] * ax[i] + ay[i] * ay[i];
        non_finite |= !std::isfinite(acceleration2 + rho[i]);
        max_acceleration2 = std::max(max_acceleration2, acceleration2);
        max_density = std::max(max_density, rho[i]);
        min_density = std::min(min_density, rho[i]);
        deviation_units += static_cast<std::int64_t>(std::min(std::abs(rho[i] - rho0) / rho0, 64.0) * 0x1p30);
    }
    survey.non_finite = non_finite;
    survey.max_density = max_density;
    survey.min_density = min_density;
    survey.deviation_units = deviation_units;
    survey.max_acceleration = max_acceleration2;  // squared until the reduction
    return survey;
}

}  // namespace

ForceSurvey survey_forces(const Particles& p, const std::vector<std::uint8_t>& owned, double rho0, Comm& comm,
                          const Threading& threading) {
    const EvenShares shares(p.size(), threading);
    std::vector<ForceSurvey> parts(shares.count);
    run_shares(shares.count, [&](std::size_t s) {
        parts[s] = survey_forces_of(p, owned.data(), rho0, shares.begin(s), shares.end(s));
    });
    ForceSurvey survey = parts[0];
    for (std::size_t s = 1; s < parts.size(); ++s) {
        survey.max_acceleration = std::max(survey.max_acceleration, parts[s].max_acceleration);
        survey.max_density = std::max(survey.max_density, parts[s].max_density);
        survey.min_density = std::min(survey.min_density, parts[s].min_density);
        survey.non_finite |= parts[s].non_finite;
        survey.deviation_units += parts[s].deviation_units;
    }
    double reduced[] = {survey.max_acceleration, survey.max_density, -survey.min_density,
                        survey.non_finite ? 1.0 : 0.0};
    comm.max_all(reduced);
    survey.max_acceleration = std::sqrt(reduced[0]);
    survey.max_density = reduced[1];
    survey.min_density = -reduced[2];
    survey.non_finite = reduced[3] != 0.0;
    return survey;
}

double elastic_energy(const Particles& particles, const std::vector<std::uint8_t>& owned, double mass,
                      const Scene& scene, Comm& comm) {
    if (!scene.terms.has(Term::pressure)) return 0.0;
    ExactSum elastic;
    const double rho0 = scene.params.rho0;
    if (scene.model == Model::consistent) {
        const TaitEquation equation = tait_equation_of(scene);
        for (std::size_t k = 0; k < particles.size(); ++k) {
            if (owned[k]) elastic.add(equation.elastic_energy(particles.rho[k]));
        }
        sum_all(comm, {&elastic});
        return mass * elastic.value();
    }
    // Per unit mass, the integral of p / rho^2 from rho0 to rho with p = k (rho - rho0).
    for (std::size_t k = 0; k < particles.size(); ++k) {
        const double ratio = particles.rho[k] / rho0;
        if (owned[k]) elastic.add(std::log(ratio) + 1.0 / ratio - 1.0);
    }
    sum_all(comm, {&elastic});
    return mass * scene.params.k * elastic.value();
}

StabilityGuard::StabilityGuard(const Scene& scene, double energy_scale)
    : speed_limit_(scene.stepping.blow_up_speed * reference_speed(scene)),
      blow_up_density_(scene.stepping.blow_up_density * scene.params.rho0),
      blow_up_energy_(scene.stepping.blow_up_energy),
      energy_scale_(energy_scale) {}

std::optional<Problem> StabilityGuard::check_motion(const MotionSurvey& survey) const {
    if (survey.non_finite || !std::isfinite(survey.energies.total)) return Problem::non_finite;
    if (survey.max_speed > speed_limit_) return Problem::speed;
    // Walls and viscosity only take energy, and pressure can only give back what compression
    // stored: more than that, beyond the discretisation error, is energy made by the scheme.
    if (baseline_.set &&
        survey.energies.total - baseline_.total > baseline_.elastic + blow_up_energy_ * energy_scale_) {
        return Problem::energy;
    }
    return std::nullopt;
}

}  // namespace sph
