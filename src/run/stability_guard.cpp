#include "sph/run/stability_guard.hpp"

#include "sph/model/consistent_model.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "sph/data/exact_sum.hpp"
#include "sph/data/thread_shares.hpp"
#include "sph/model/lanes.hpp"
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

constexpr LaneMask sign_bits = {std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::min()};

// a + b as the hardware adds them, wrapping: the units of a NaN density are the lowest int64.
std::int64_t wrapping_sum(std::int64_t a, std::int64_t b) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
}

Lanes magnitude_of(Lanes value) {
    return reinterpret_cast<Lanes>(reinterpret_cast<LaneMask>(value) & ~sign_bits);
}

// |rho - rho0| / rho0, at most 64, in whole units of 2^-30, for two particles at once: the
// integer part as a conversion would take it (toward zero; the lowest int64 for NaN), found with
// doubles and integer lanes, since SSE2 converts no lanes of doubles to 64-bit integers. At most
// 2^36, so adding 2^52 rounds it to a whole number, and that number's bits are 2^52's plus it.
LaneMask deviation_units_of(Lanes rho, double rho0) {
    const Lanes ratio = magnitude_of(rho - rho0) / rho0;
    const Lanes units = min_of(ratio, Lanes{} + 64.0) * 0x1p30;
    const Lanes rounded = (units + 0x1p52) - 0x1p52;
    const Lanes whole = rounded - keep_if(rounded > units, Lanes{} + 1.0);
    const LaneMask count = reinterpret_cast<LaneMask>(whole + 0x1p52) - std::bit_cast<std::int64_t>(0x1p52);
    return select(units != units, sign_bits, count);
}

// Two particles at a time (lanes.hpp): the same comparisons as one at a time, lane by lane, so
// the maxima and minima are the same; the counts are integers. `EveryOwned`: no slot of the
// share is a halo's; otherwise one not owned counts as nothing (no acceleration, no density, no
// units). The missing partner of a last odd particle counts as nothing either way.
template <bool EveryOwned>
ForceSurvey survey_forces_of(const Particles& p, const std::uint8_t* owned, double rho0, std::size_t begin,
                             std::size_t end) {
    ForceSurvey survey;
    const double *ax = p.ax.data(), *ay = p.ay.data(), *rho = p.rho.data();
    constexpr double infinity = std::numeric_limits<double>::infinity();
    Lanes max_acceleration2 = Lanes{} + survey.max_acceleration, max_density = Lanes{} + survey.max_density,
          min_density = Lanes{} + survey.min_density;
    LaneMask non_finite{}, deviation_units{};
    // `Masked`: only the lanes `counted` sets count.
    const auto survey_two = [&]<bool Masked>(Lanes ax2, Lanes ay2, Lanes rho2, LaneMask counted,
                                             std::bool_constant<Masked>) {
        const Lanes acceleration2 = ax2 * ax2 + ay2 * ay2;
        const LaneMask finite = magnitude_of(acceleration2 + rho2) <= std::numeric_limits<double>::max();
        const LaneMask units = deviation_units_of(rho2, rho0);
        Lanes for_max = rho2, for_min = rho2, counted_acceleration2 = acceleration2;
        if constexpr (Masked) {
            non_finite |= counted & ~finite;
            deviation_units += counted & units;
            for_max = select(counted, rho2, Lanes{} - infinity);
            for_min = select(counted, rho2, Lanes{} + infinity);
            counted_acceleration2 = keep_if(counted, acceleration2);
        } else {
            non_finite |= ~finite;
            deviation_units += units;
        }
        max_acceleration2 = max_of(max_acceleration2, counted_acceleration2);
        max_density = max_of(max_density, for_max);
        min_density = min_of(min_density, for_min);
    };
    const auto counted_of = [&](std::size_t i, std::size_t partner) {
        return LaneMask{-static_cast<std::int64_t>(EveryOwned || owned[i] != 0),
                        -static_cast<std::int64_t>(partner < end && (EveryOwned || owned[partner] != 0))};
    };
    std::size_t i = begin;
    for (; i + lane_count <= end; i += lane_count) {
        survey_two(load_lanes(ax + i), load_lanes(ay + i), load_lanes(rho + i),
                   EveryOwned ? LaneMask{} : counted_of(i, i + 1), std::bool_constant<!EveryOwned>{});
    }
    if (i < end)
        survey_two(Lanes{ax[i], 0.0}, Lanes{ay[i], 0.0}, Lanes{rho[i], 0.0}, counted_of(i, end), std::true_type{});
    for (std::uint32_t lane = 0; lane < lane_count; ++lane) {
        survey.non_finite = survey.non_finite || non_finite[lane] != 0;
        survey.max_acceleration =
            std::max(survey.max_acceleration, max_acceleration2[lane]);  // squared until the reduction
        survey.max_density = std::max(survey.max_density, max_density[lane]);
        survey.min_density = std::min(survey.min_density, min_density[lane]);
        survey.deviation_units = wrapping_sum(survey.deviation_units, deviation_units[lane]);
    }
    return survey;
}

}  // namespace

ForceSurvey survey_forces(const Particles& p, const std::vector<std::uint8_t>& owned, double rho0, Comm& comm,
                          const Threading& threading) {
    const EvenShares shares(p.size(), threading);
    std::vector<ForceSurvey> parts(shares.count);
    run_shares(shares.count, [&](std::size_t s) {
        const std::size_t begin = shares.begin(s), end = shares.end(s);
        // A share with no halo slot (every share on one rank) needs no mask.
        const bool every_owned = begin == end || std::memchr(owned.data() + begin, 0, end - begin) == nullptr;
        parts[s] = every_owned ? survey_forces_of<true>(p, owned.data(), rho0, begin, end)
                               : survey_forces_of<false>(p, owned.data(), rho0, begin, end);
    });
    ForceSurvey survey = parts[0];
    for (std::size_t s = 1; s < parts.size(); ++s) {
        survey.max_acceleration = std::max(survey.max_acceleration, parts[s].max_acceleration);
        survey.max_density = std::max(survey.max_density, parts[s].max_density);
        survey.min_density = std::min(survey.min_density, parts[s].min_density);
        survey.non_finite |= parts[s].non_finite;
        survey.deviation_units = wrapping_sum(survey.deviation_units, parts[s].deviation_units);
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
