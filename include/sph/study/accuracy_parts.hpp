#pragma once
// What the accuracy study's files share: the coursework model's studies and the page
// (accuracy.cpp), the consistent model's studies (consistent_accuracy.cpp), and the layers of a
// resting tank that both measure (tank_layers.cpp).

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "sph/render/chart.hpp"
#include "sph/study/accuracy_findings.hpp"
#include "sph/study/study.hpp"

namespace sph::study {

/// `overrides` followed by `more`.
inline std::vector<std::string> with(std::vector<std::string> overrides, const std::vector<std::string>& more) {
    overrides.insert(overrides.end(), more.begin(), more.end());
    return overrides;
}

/// One line on stderr per measured point, as the study goes.
void log_point(const Point& p);

/// Particles' pressures by layer of a resting tank: layer (round(y / spacing)) -> (sum of p, count).
using Layers = std::map<long, std::pair<double, double>>;
/// Adds the particles' pressures to their layers; returns the highest particle's height [m].
double add_to_layers(const Particles& all, double spacing, Layers& layers);
/// The RMS error of the layers' mean pressures against rho0 g (H - y) over rho0 g H, and the
/// interior gradient (two layers away from the floor and the surface) over -rho0 g.
std::array<double, 2> profile_error(const Layers& layers, double H, double spacing, double rho0, double g);
/// profile_error of one state, H the highest particle's height plus half a spacing.
std::array<double, 2> tank_profile(const Particles& all, double spacing, double rho0, double g);
/// A tank row's last columns (the run's largest density deviation and wall time), and the point, logged.
void end_row(Row row, const Point& p, std::vector<Row>& rows);

/// The colour of the k-th curve of a figure.
render::Colour colour_of(std::size_t index);

/// A file's "time,value" rows; comments (#) and the header line are skipped.
Measurements read_measurements(const std::filesystem::path& file);

/// The dam break's column of width a and height 2a at each resolution h [m], for both models and
/// schemes and both time-step modes: its surge front against `fronts` and its height at the wall
/// against `heights` (Martin & Moyce 1952), and the consistent model's front curves.
void surge_front(const Measurements& fronts, const Measurements& heights, const std::vector<double>& resolutions,
                 AccuracyFindings& findings);
/// The consistent model's fronts against time beside the measured points.
void draw_front_curves(const std::vector<FrontCurve>& curves, const Measurements& data,
                       const std::filesystem::path& file);

/// The consistent model's resting tank at each resolution h [m] (= spacing) and smoothing length per spacing `ratio`.
void consistent_tank(const std::vector<double>& resolutions, double ratio, AccuracyFindings& findings,
                     std::vector<Row>& rows);
/// The consistent model's energy without dissipation at each dt [s] (inviscid_energy_error).
void consistent_energy(const std::vector<double>& steps, AccuracyFindings& findings, std::vector<Row>& rows);

}  // namespace sph::study
