// Google Benchmark for the in-situ outputs of one snapshot, at the coursework's 651 particles (the
// block drop) and at the refined dam break's 102,400: its .vtp file, written into a temporary
// folder, and its frame at 1024 x 1024, rendered and read back (on the display a run would use;
// skipped when there is none). items_per_second is particles per second.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <unistd.h>

#include "sph/io/run_config.hpp"
#include "sph/io/visual_outputs.hpp"
#include "sph/render/frame_renderer.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/render/png_file.hpp"
#include "sph/render/vtp_series.hpp"
#include "sph/run/simulation.hpp"

namespace {

struct Snapshot {
    explicit Snapshot(const std::vector<std::string>& arguments) : scene(sph::load_run_config(arguments).scene) {
        sph::SerialComm comm;
        sph::Simulation simulation(scene, comm);
        for (int s = 0; s < 100; ++s) simulation.step();  // moving, so that no array is constant
        particles = simulation.particles();
    }
    sph::Scene scene;
    sph::Particles particles;
};

const Snapshot& block_drop() {
    static const Snapshot snapshot({"--case", "block-drop"});
    return snapshot;
}

const Snapshot& refined_dam_break() {
    static const Snapshot snapshot({"--case", "dam-break", "--h", "0.000625", "--dt", "6.25e-6"});
    return snapshot;
}

void write_vtp_benchmark(benchmark::State& state, const sph::Particles& particles) {
    const auto folder = std::filesystem::temp_directory_path() / ("sph-bench-vtp-" + std::to_string(getpid()));
    std::filesystem::create_directories(folder);
    // A new file each time, as in a run: a rename over an existing file makes the file system
    // write the old one out first, which a run never waits for.
    const auto file = folder / "particles.vtp";
    for (auto _ : state) {
        state.PauseTiming();
        std::filesystem::remove(file);
        state.ResumeTiming();
        sph::render::write_vtp(particles, 0.5, file);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(particles.size()));
    state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(file));
    std::filesystem::remove_all(folder);
}

// One display for the whole program, made when first needed; null when none can be.
sph::render::HeadlessDisplay* display() {
    static const std::unique_ptr<sph::render::HeadlessDisplay> made = []() -> std::unique_ptr<sph::render::HeadlessDisplay> {
        try {
            return sph::render::HeadlessDisplay::prepare(1024, 1024);
        } catch (const sph::CannotRender&) {
            return nullptr;
        }
    }();
    return made.get();
}

void frame_benchmark(benchmark::State& state, const Snapshot& snapshot, bool antialias = false) {
    if (display() == nullptr) {
        state.SkipWithError("no display to render on");
        return;
    }
    const sph::Scene& scene = snapshot.scene;
    sph::render::FrameRenderer renderer(
        {scene.visuals.color_by, {0.0, 3.0}, 1024, 1024, scene.params.h, scene.name, scene.box,
         scene.visuals.colormap, antialias});
    sph::render::RgbImage image;
    for (auto _ : state) {
        renderer.render(snapshot.particles, 0.5);
        renderer.read_pixels(image);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(snapshot.particles.size()));
}

void BM_WriteVtpBlockDrop(benchmark::State& state) { write_vtp_benchmark(state, block_drop().particles); }
void BM_WriteVtpRefinedDamBreak(benchmark::State& state) { write_vtp_benchmark(state, refined_dam_break().particles); }
void BM_FrameBlockDrop(benchmark::State& state) { frame_benchmark(state, block_drop()); }
void BM_FrameRefinedDamBreak(benchmark::State& state) { frame_benchmark(state, refined_dam_break()); }
void BM_FrameBlockDropAntialiased(benchmark::State& state) { frame_benchmark(state, block_drop(), true); }

BENCHMARK(BM_WriteVtpBlockDrop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteVtpRefinedDamBreak)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameBlockDrop)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameRefinedDamBreak)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameBlockDropAntialiased)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
