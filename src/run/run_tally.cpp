#include "sph/run/run_tally.hpp"

#include <algorithm>

namespace sph {

void RunTally::add(const MotionSurvey& survey) {
    max_speed = std::max(max_speed, survey.max_speed);
}

void RunTally::add(const ForceSurvey& survey, double rho0) {
    // Both halves are exact doubles (the high one a multiple of 2^32 below 2^63).
    const std::int64_t units = survey.deviation_units;
    density_deviation.add(static_cast<double>(units - (units & 0xffffffff)));
    density_deviation.add(static_cast<double>(units & 0xffffffff));
    max_density_deviation =
        std::max({max_density_deviation, (survey.max_density - rho0) / rho0, (rho0 - survey.min_density) / rho0});
    max_density = std::max(max_density, survey.max_density);
}

ErrorProxies RunTally::proxies(Comm& comm, std::size_t particles, long surveyed_steps, double mass) const {
    ExactSum deviation = density_deviation, removed = wall_removed;
    sum_all(comm, {&deviation, &removed});
    ErrorProxies proxies;
    const double surveyed = static_cast<double>(particles) * static_cast<double>(surveyed_steps);
    proxies.max_density_deviation = max_density_deviation;
    proxies.mean_density_deviation = surveyed > 0 ? deviation.value() * 0x1p-30 / surveyed : 0.0;
    proxies.wall_energy_removed = 0.5 * mass * removed.value();
    proxies.max_speed = max_speed;
    proxies.max_density = max_density;
    return proxies;
}

RunTally RunTally::summed(Comm& comm) const {
    RunTally whole = *this;
    sum_all(comm, {&whole.density_deviation, &whole.wall_removed});
    return whole;
}

RunTally RunTally::share(int rank) const {
    RunTally part = *this;
    if (rank != 0) part.density_deviation = part.wall_removed = ExactSum{};
    return part;
}

}  // namespace sph
