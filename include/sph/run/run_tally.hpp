#pragma once
// What a run measures of its own accuracy as it goes, for run.json and the summary line: exact
// sums and reduced maxima, so the same on any number of ranks.

#include <cstddef>
#include <cstdint>

#include "sph/data/exact_sum.hpp"
#include "sph/parallel/comm.hpp"
#include "sph/run/stability_guard.hpp"

namespace sph {

/// How accurate the run was, beside what it cost.
struct ErrorProxies {
    double max_density_deviation = 0.0;   ///< largest |rho - rho0| / rho0 over particles and steps
    double mean_density_deviation = 0.0;  ///< its mean over particles and steps
    double wall_energy_removed = 0.0;     ///< kinetic energy the walls took [J per m of depth]
    double max_speed = 0.0;               ///< largest speed over particles and steps [m/s]
    double max_density = 0.0;             ///< largest density over particles and steps [kg/m^3]
};

struct RunTally {
    ExactSum density_deviation;  ///< this rank's, in units of 2^-30
    ExactSum wall_removed;       ///< this rank's sum of (1 - e^2) u^2 over wall hits [m^2/s^2]
    double max_density_deviation = 0.0, max_speed = 0.0, max_density = 0.0;
    /// Particles removed for leaving the box (scene key exclude), over every rank: the same
    /// number everywhere.
    std::int64_t excluded = 0;

    void add(const MotionSurvey& survey);
    void add(const ForceSurvey& survey, double rho0);
    /// The proxies over `surveyed_steps` surveys of `particles` particles of mass `mass`. Collective.
    ErrorProxies proxies(Comm& comm, std::size_t particles, long surveyed_steps, double mass) const;
    /// The tally of the whole run: the sums over every rank (the maxima already are). Collective.
    RunTally summed(Comm& comm) const;
    /// This rank's part of a whole run's tally when the run continues on `rank`: rank 0 carries
    /// the sums, the others start them from zero.
    RunTally share(int rank) const;
};

}  // namespace sph
