#pragma once
// The stability map's runs as its CSV files hold them: written by the sweeps (stability_map.cpp),
// read back by the pages (stability_pages.cpp), so that a page can be redrawn, with the
// coefficients in use, without running anything again.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/model/time_step.hpp"

namespace sph::study {

/// One run of a sweep: a scene at one h, one value of the swept key and one dt.
struct MapRun {
    std::string scene;     ///< the case's name
    std::string model;     ///< coursework or consistent
    double h = 0.0;        ///< [m]
    double geometry = 1.0; ///< the factor the case's box and particles were scaled by (1: as written)
    std::string line;      ///< the sweep: k, mu, mu-soft or c0
    std::string key;       ///< the swept scene key
    double value = 0.0;
    double dt = 0.0;       ///< [s]
    std::string outcome;   ///< reference, stable or unstable
    std::string reason;    ///< unstable: non-finite, departed or outran
    /// RMS distance at T from the reference run (the same scene at a sixteenth of the grid's unit),
    /// over the particle spacing.
    double departure = 0.0;
    /// The departure beyond which the run counts as unstable (departure_limit).
    double departure_threshold = 0.0;
    /// dt over the smallest value each limit took in the reference run (0: the limit never applied):
    /// the dt / limit the run's steps had against the flow they should have followed, where its own
    /// limits, once it goes unstable, describe its blow-up.
    std::array<double, limit_count> numbers{};
    std::string grid_limit;                     ///< acoustic or viscous: the limit the dt grid is counted in
    double speed_ratio = 0.0;    ///< the largest speed over the reference speed
    double density_ratio = 0.0;  ///< the largest density over rho0
    double energy_growth = 0.0;  ///< the largest growth the energy test measures, of the energy scale
    long steps = 0;
};

/// A finite run counts as unstable when it departs from the reference by more than this many times
/// the departure of the line's first run (its floor: the grid's smallest dt, twice the reference's),
/// and by at least this many spacings. Not one spacing: with little viscosity, or stiff, neighbours
/// trade places along a different path at any dt (the floor reaches two to three spacings in the
/// stiffest lines), while a run that blows up scatters its particles by tens of spacings.
constexpr double departure_limit = 3.0;
/// A finite run also counts as unstable when its largest speed exceeds this many times the
/// reference run's: a blow-up late in a run has made its speeds before it has moved its particles.
/// Not three: one particle's splash can reach four to seven times the reference's largest speed in
/// a run that stays with the reference.
constexpr double speed_departure_limit = 10.0;

void write_map_csv(const std::filesystem::path& file, const std::vector<MapRun>& runs);
std::vector<MapRun> read_map_csv(const std::filesystem::path& file);

/// Redraws docs/stability.md's generated sections and the maps' figures from every map CSV in
/// `docs`/stability/, with the coefficients in use.
void write_stability_pages(const std::filesystem::path& docs);

}  // namespace sph::study
