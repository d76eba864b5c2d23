#pragma once
// The ParaView-ready series: one .vtp file per snapshot (binary, appended, LZ4-compressed) with the
// points and arrays velocity, speed, density, pressure and id, and a .pvd collection that lists
// every file with its simulated time, so ParaView opens the series as one time-dependent dataset.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "sph/data/particles.hpp"

namespace sph::render {

/// Writes one snapshot at simulated time `time` [s] as a .vtp file; the time is its field data
/// TimeValue (VTK's name, which ParaView reads), so that a file alone knows its time.
void write_vtp(const Particles& particles, double time, const std::filesystem::path& file);

class PvdCollection {
public:
    explicit PvdCollection(std::filesystem::path file) : file_(std::move(file)) {}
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
    Entries entries_;
};

}  // namespace sph::render
