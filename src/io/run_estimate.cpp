#include "sph/io/run_estimate.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <system_error>

#include "sph/data/names.hpp"
#include "sph/io/config_error.hpp"
#include "sph/model/initial_conditions.hpp"

namespace sph {
namespace {

// Measured with /usr/bin/time -v (maximum resident set) on dam breaks of 102,400 and 409,600
// particles writing only energy.txt (278 bytes per particle: its cell, and its interacting pairs
// and the force terms' sums, 46 of them) and on two points in boxes of 1e3 and 1e5
// cells across (per column or row of cells, 7 bytes in a process of 1 rank and 19 in each of 2,
// 26 more in each of 4 ranks cut into 2 x 2 blocks than on 1: the blocks' owners, the load
// balance's histograms, the sort's); a process holds 31 MB before its first particle. Rank 0 also
// gathers the whole set for its outputs.
constexpr double bytes_per_particle = 280, bytes_per_line = 33, bytes_per_process = 31e6, bytes_gathered = 72;
// Measured on the coursework scenes' outputs: a line of energy.txt, a particle in output.txt, in
// a .vtp file (LZ4) and in a checkpoint; a pixel of a PNG frame (they compress well; 0.19 bytes
// at 128 x 128, 0.026 at 1024 x 1024).
constexpr double bytes_per_energy_line = 74, bytes_per_position = 40, bytes_per_vtp_particle = 80,
                 bytes_per_checkpoint_particle = 56, bytes_per_pixel = 0.2, bytes_per_file = 4096;
double available_memory() {
    std::ifstream meminfo("/proc/meminfo");
    for (std::string key; meminfo >> key;) {
        double kilobytes = 0;
        meminfo >> kilobytes;
        if (key == "MemAvailable:") return kilobytes * 1024;
        meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
    const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size)
                                 : std::numeric_limits<double>::infinity();
}

// Free space where `folder` is, or will be: that of its nearest existing ancestor.
double free_disk(std::filesystem::path folder) {
    folder = std::filesystem::absolute(folder);
    std::error_code error;
    while (!std::filesystem::exists(folder, error) && folder.has_parent_path() && folder != folder.parent_path()) {
        folder = folder.parent_path();
    }
    const auto space = std::filesystem::space(folder, error);
    return error ? std::numeric_limits<double>::infinity() : static_cast<double>(space.available);
}

}  // namespace

std::string bytes_text(double bytes) {
    const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB"};
    int unit = 0;
    while (bytes >= 1000 && unit < 5) {
        bytes /= 1000;
        ++unit;
    }
    char text[32];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, units[unit]);
    return text;
}

RunEstimate estimate_run(const Scene& scene, int ranks, int local_ranks) {
    RunEstimate e;
    const ModelParams& p = scene.params;
    e.particles = particle_count(scene);
    e.columns = static_cast<std::uint64_t>(std::floor(scene.box.width() / p.h)) + 1;
    e.rows = static_cast<std::uint64_t>(std::floor(scene.box.height() / p.h)) + 1;
    e.outputs = static_cast<std::uint64_t>(std::min(std::llround(p.T / p.dt), std::numeric_limits<long long>::max()));
    const double n = static_cast<double>(e.particles);
    if (scene.visuals.snapshots()) e.frames = e.outputs / static_cast<std::uint64_t>(scene.visuals.frame_every) + 2;

    const double share = static_cast<double>(local_ranks) / static_cast<double>(ranks);
    e.memory_bytes = local_ranks * (bytes_per_process + bytes_per_line * static_cast<double>(e.columns + e.rows)) +
                     share * bytes_per_particle * n + bytes_gathered * n;
    const Outputs& out = scene.outputs;
    const double frames = static_cast<double>(e.frames);
    double disk = 0;
    if (out.has(Output::energy)) disk += bytes_per_energy_line * (static_cast<double>(e.outputs) + 1);
    if (out.has(Output::positions)) disk += bytes_per_position * n;
    if (out.has(Output::vtp)) disk += frames * (bytes_per_file + bytes_per_vtp_particle * n);
    if (out.has(Output::frames)) {
        disk += frames * (bytes_per_file + bytes_per_pixel * scene.visuals.width * scene.visuals.height);
    }
    if (scene.checkpoint_every > 0)
        disk += 2 * (bytes_per_file + bytes_per_checkpoint_particle * n);  // and its partial
    e.disk_bytes = disk + 4 * bytes_per_file;                              // run.json, energy.png, the .pvd, the lock
    return e;
}

void check_resources(const RunEstimate& e, const std::filesystem::path& output_dir, bool check_disk) {
    const std::string particles = std::to_string(e.particles) + " particles";
    const double memory = available_memory();
    if (e.memory_bytes > memory) {
        throw ConfigError("the run would need about " + bytes_text(e.memory_bytes) + " of memory (" + particles +
                          "), more than the " + bytes_text(memory) +
                          " available here: use a larger spacing, fewer particles or fewer ranks");
    }
    if (!check_disk) return;
    const double disk = free_disk(output_dir);
    if (e.disk_bytes > disk) {
        throw ConfigError("the run would write about " + bytes_text(e.disk_bytes) + " (" + std::to_string(e.outputs) +
                          " lines of energy.txt, " + std::to_string(e.frames) + " snapshots of " + particles +
                          "), more than the " + bytes_text(disk) + " free for " + output_dir.string() +
                          ": use a shorter T, a larger dt, a larger frame-every or fewer outputs");
    }
}

std::string long_run_note(const RunEstimate& e) {
    if (e.outputs <= 100'000'000) return {};
    return "a long run: " + std::to_string(e.outputs) + " output times of " + std::to_string(e.particles) +
           " particles; its files will be about " + bytes_text(e.disk_bytes);
}

}  // namespace sph
