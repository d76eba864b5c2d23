#pragma once
// What a run will need, estimated from the scene before anything is allocated or written: the
// memory of its particles and of the cells, and the size of its files. A run that cannot fit is bad
// input (exit 2, with the estimate); a very long one says so in its first line.

#include <cstdint>
#include <filesystem>
#include <string>

#include "sph/data/scene.hpp"

namespace sph {

struct RunEstimate {
    std::uint64_t particles = 0;
    std::uint64_t columns = 0;  ///< cells of h across the box (only occupied cells are stored)
    std::uint64_t rows = 0;     ///< cells of h up the box
    std::uint64_t outputs = 0;  ///< output times (lines of energy.txt); steps, in fixed mode
    std::uint64_t frames = 0;   ///< snapshots (frames and .vtp files)
    double memory_bytes = 0;    ///< on this machine, for its `local_ranks` ranks
    double disk_bytes = 0;      ///< of the files the run writes
};

/// `ranks` in the job, `local_ranks` of them on this machine.
RunEstimate estimate_run(const Scene& scene, int ranks, int local_ranks);

/// Throws ConfigError with the estimate when the run would need more memory than this machine
/// has available or (`check_disk`: the rank that writes)
/// more disk than is free where `output_dir` goes.
void check_resources(const RunEstimate& estimate, const std::filesystem::path& output_dir, bool check_disk);

/// A line for a run of more than 1e8 output times: its files' size. Empty for a shorter run.
std::string long_run_note(const RunEstimate& estimate);

/// "1.5 GB", "730 kB".
std::string bytes_text(double bytes);

}  // namespace sph
