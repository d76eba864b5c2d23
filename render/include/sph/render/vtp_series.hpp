#pragma once
// The ParaView-ready series: one .vtp file per snapshot (binary, appended, LZ4-compressed) with the
// points and arrays velocity, speed, density, pressure and id, and a .pvd collection that lists
// every file with its simulated time, so ParaView opens the series as one time-dependent dataset.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "sph/data/domain.hpp"
#include "sph/data/particles.hpp"

class vtkPolyData;

namespace sph::render {

/// Writes one snapshot at simulated time `time` [s] as a .vtp file; the time is its field data
/// TimeValue (VTK's name, which ParaView reads), so that a file alone knows its time.
void write_vtp(const Particles& particles, double time, const std::filesystem::path& file);

/// The walls as a band round the box: its inner edge where the discs of particles resting
/// against a wall end (a clamped particle stops at h from the box's side; a disc of radius h/2
/// reaches to h/2 from it), its outer edge at least `thickness` further out [m]. Four quads.
/// Its corners lie at height `z`.
void make_wall_band(const Domain& box, double h, double thickness, double z, vtkPolyData* band);
/// The walls' band, from the box's sides to h/2 inside, as box.vtp: the series' second dataset.
void write_box_vtp(const Domain& box, double h, const std::filesystem::path& file);
/// Walls of dummy particles (boundary_particles.hpp), their fixed positions as vertices, as
/// boundary.vtp: the series' third dataset.
void write_boundary_vtp(const std::vector<double>& x, const std::vector<double>& y, const std::filesystem::path& file);

class PvdCollection {
public:
    /// `static_files` (relative to the .pvd's folder) are listed at every time as parts 1, 2, ...
    explicit PvdCollection(std::filesystem::path file, std::vector<std::string> static_files = {})
        : file_(std::move(file)), static_files_(std::move(static_files)) {}
    /// Adds a dataset (a path relative to the .pvd's folder) at simulated time `time` [s] and
    /// rewrites the collection, so that it lists every file written so far even if the run stops.
    void add(double time, const std::string& relative_path);

    using Entries = std::vector<std::pair<double, std::string>>;
    const Entries& entries() const { return entries_; }
    /// Continues a series from `entries` (what entries() was then) and rewrites the collection:
    /// a run put back to a checkpoint drops what came after it.
    void restore(Entries entries);

private:
    void write() const;

    std::filesystem::path file_;
    std::vector<std::string> static_files_;
    Entries entries_;
};

}  // namespace sph::render
