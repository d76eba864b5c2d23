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

/// The consistent model's surge front against time (fixed steps), beside Martin & Moyce's points.
struct FrontCurve {
    double h = 0;
    std::vector<double> T, Z;  ///< T = t sqrt(2 g / a), Z = x_front / a, at every output time
    double raw_error = NAN;     ///< RMS of Z against the measured points, at their times
    double lag = 0;             ///< the delay of the run that fits the points best
    double lagged_error = NAN;  ///< the RMS then
    /// dZ/dT over the measured points from T = speed_from on: the run's and the measurements'.
    double speed = NAN, measured_speed = NAN;
    /// How far the run's front and the measured one move between the first two measured times.
    double start_move = NAN, measured_start_move = NAN;
    std::array<double, 2> start_times{};  ///< those times
};
inline constexpr double speed_from = 1.19;

/// Measured points of a curve: (time, value), in the units of the file's header.
struct Measurements {
    std::vector<double> T, Z;
};
/// The RMS difference of a curve (times, values), interpolated linearly and delayed by `lag`,
/// from the measured points within its times.
double rms_against(const std::vector<double>& times, const std::vector<double>& values, const Measurements& data,
                   double lag = 0.0);
/// Fills in how `curve` compares with the measured front `data` (Martin & Moyce's points, whose
/// third is at T = speed_from): its RMS difference, the delay that fits best and the RMS then,
/// the front's speed of both past their start, and how far each moves over the first two points.
void compare_front(FrontCurve& curve, const Measurements& data);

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

/// The consistent model's resting tank at one resolution (h = spacing) and smoothing ratio.
struct ConsistentTankFindings {
    double h = 0;
    double ratio = 1.3;  ///< smoothing length per spacing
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
    std::vector<FrontCurve> fronts;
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
