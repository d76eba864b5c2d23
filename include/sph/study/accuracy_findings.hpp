#pragma once
// What the accuracy study measured, shared by the runs (accuracy.cpp) and the page's reading of
// them (accuracy_reading.cpp), which quotes only these measurements.

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "sph/study/study.hpp"

namespace sph::study {

struct Point {
    std::string study, scene, scheme, mode;
    double resolution;  ///< dt (time studies) or h (resolution studies)
    RunResult result;
    double error;       ///< NaN when the run did not complete
};

inline const char* const scheme_names[] = {"coursework", "second-order"};
/// The surge front of the consistent model, a study of its own beside the coursework model's.
inline const char* const surge_study = "resolution: surge front";
inline const char* const consistent_surge_study = "resolution: surge front, consistent model";
/// The column's height at the wall in the same runs: "resolution: column height[, consistent model]".
inline std::string column_height_study_of(const std::string& surge) {
    return "resolution: column height" + surge.substr(std::string(surge_study).size());
}

/// A resting tank's pressure profile at the times it is sampled.
struct TankCase {
    double h, spacing;
};
struct TankFindings {
    TankCase layout;
    static constexpr std::array<double, 3> times = {1.0, 3.0, 10.0};  ///< [s]
    std::array<double, 3> error{}, gradient{};  ///< RMS error / (rho0 g H) and gradient / (-rho0 g) at each time
    double potential_swing = 0;  ///< (max - min) / (2 mean) of E_p from the first sample time to the last
    std::size_t particles = 0;
    bool stable = false;
};

/// The consistent model's resting tank at one resolution (h = spacing).
struct ConsistentTankFindings {
    double h = 0;
    static constexpr std::array<double, 3> times = {1.0, 2.0, 3.0};  ///< [s]
    std::array<double, 3> error{};  ///< RMS error / (rho0 g H) at each time
    double averaged_error = NAN;    ///< of the pressures averaged over the last second
    std::size_t particles = 0;
    bool stable = false;
};

/// Observed order of one time study: the least-squares slope and the order between each pair of
/// successive steps, from the largest step down.
struct OrderFindings {
    std::string scene, scheme;
    double fitted = 0;
    std::vector<double> pairwise;
    std::size_t runs = 0;
};

struct AccuracyFindings {
    std::vector<Point> points;
    std::vector<TankFindings> tanks;
    std::vector<ConsistentTankFindings> consistent_tanks;
    /// The consistent model's inviscid energy error at each dt.
    struct EnergyError {
        double dt, error, initial;
    };
    std::vector<EnergyError> consistent_energy;
    std::vector<OrderFindings> orders;
    std::array<double, 2> free_fall{};  ///< largest deviation of each scheme [m]
};

/// The page's reading of the findings: every figure in it is one of theirs.
std::string accuracy_reading(const AccuracyFindings& findings);

}  // namespace sph::study
