// How a run's surge front compares with measured points: RMS difference, the delay that fits
// best, and the front's speed.

#include <algorithm>
#include <cmath>

#include "sph/study/accuracy_findings.hpp"

namespace sph::study {
namespace {

// A curve (times, values) at `t`, interpolated linearly (extrapolated from its ends).
double value_at(const std::vector<double>& times, const std::vector<double>& values, double t) {
    const auto at = std::lower_bound(times.begin(), times.end(), t) - times.begin();
    const auto k = std::clamp<std::ptrdiff_t>(at, 1, static_cast<std::ptrdiff_t>(times.size()) - 1);
    const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
    return values[k - 1] + w * (values[k] - values[k - 1]);
}

// The least-squares slope of (T, Z).
double slope(const std::vector<double>& T, const std::vector<double>& Z) {
    const double n = static_cast<double>(T.size());
    double t = 0, z = 0, tt = 0, tz = 0;
    for (std::size_t i = 0; i < T.size(); ++i) t += T[i], z += Z[i], tt += T[i] * T[i], tz += T[i] * Z[i];
    return (n * tz - t * z) / (n * tt - t * t);
}

}  // namespace

double rms_against(const std::vector<double>& times, const std::vector<double>& values, const Measurements& data,
                   double lag) {
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < data.T.size(); ++i) {
        if (data.T[i] - lag > times.back()) continue;
        const double Z = value_at(times, values, data.T[i] - lag);
        sum += (Z - data.Z[i]) * (Z - data.Z[i]);
        ++count;
    }
    return std::sqrt(sum / static_cast<double>(count));
}

// The delay is searched in steps of 0.001 up to the first measured time, so that every point keeps
// a run's value before it.
void compare_front(FrontCurve& curve, const Measurements& data) {
    curve.raw_error = rms_against(curve.T, curve.Z, data);
    curve.lagged_error = curve.raw_error;
    for (int step = 1; step <= static_cast<int>(1000 * data.T.front()); ++step) {
        const double lag = step / 1000.0, error = rms_against(curve.T, curve.Z, data, lag);
        if (error < curve.lagged_error) curve.lagged_error = error, curve.lag = lag;
    }
    std::vector<double> T, measured, run;
    for (std::size_t i = 0; i < data.T.size(); ++i) {
        if (data.T[i] < speed_from || data.T[i] > curve.T.back()) continue;
        T.push_back(data.T[i]);
        measured.push_back(data.Z[i]);
        run.push_back(value_at(curve.T, curve.Z, data.T[i]));
    }
    curve.measured_speed = slope(T, measured);
    curve.speed = slope(T, run);
    curve.start_move = value_at(curve.T, curve.Z, data.T[1]) - value_at(curve.T, curve.Z, data.T[0]);
    curve.measured_start_move = data.Z[1] - data.Z[0];
    curve.start_times = {data.T[0], data.T[1]};
}

}  // namespace sph::study
