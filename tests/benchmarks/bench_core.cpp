// Google Benchmark for the core loops on the refined dam break (h = 0.000625: 102,400 particles,
// dt scaled to keep c dt / h fixed). items_per_second is particles per second for one pass, and
// particle-steps per second for BM_Step.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "sph/io/run_config.hpp"
#include "sph/model/density.hpp"
#include "sph/model/integrator.hpp"
#include "sph/model/pair_loop.hpp"
#include "sph/run/simulation.hpp"

namespace {

sph::Scene refined_dam_break(const char* scheme = "coursework") {
    return sph::load_run_config({"--case", "dam-break", "--h", "0.000625", "--dt", "6.25e-6", "--scheme", scheme})
        .scene;
}

// A state a little into the collapse, so that neighbours are closer than the initial lattice.
struct Developed {
    explicit Developed(const char* scheme = "coursework") : simulation(refined_dam_break(scheme), comm) {
        for (int s = 0; s < 100; ++s) simulation.step();
    }
    sph::SerialComm comm;
    sph::Simulation simulation;
};

Developed& developed() {
    static Developed state;
    return state;
}

// Binning as a step meets it: last step's cell order with the positions one step on (nearly
// sorted), and, for the worst case, a random order. Each iteration bins a fresh copy; the copy
// is not timed.
void bin_benchmark(benchmark::State& state, const sph::Particles& unsorted) {
    sph::CellGrid grid(developed().simulation.params().h);
    sph::Particles particles;
    for (auto _ : state) {
        state.PauseTiming();
        particles = unsorted;
        state.ResumeTiming();
        grid.bin(particles);
        benchmark::DoNotOptimize(particles.x.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(unsorted.size()));
}

void BM_GridBin(benchmark::State& state) {
    sph::Particles moved = developed().simulation.particles();
    sph::drift(moved, developed().simulation.params().dt);  // one step on
    bin_benchmark(state, moved);
}

void BM_GridBinShuffled(benchmark::State& state) {
    const sph::Particles& sorted = developed().simulation.particles();
    std::vector<std::uint32_t> order(sorted.size());
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), std::mt19937(3));
    sph::Particles shuffled = sorted;
    std::vector<double> scratch;
    std::vector<std::int64_t> id_scratch;
    shuffled.permute(order, scratch, id_scratch);
    bin_benchmark(state, shuffled);
}

// The developed state binned, with its densities and pairs, as the force pass meets it.
struct Binned {
    Binned() : particles(developed().simulation.particles()), grid(developed().simulation.params().h) {
        grid.bin(particles);
        sph::compute_density(particles, grid, kernels, simulation.mass(), bands);
    }
    const sph::Simulation& simulation = developed().simulation;
    const sph::Kernels kernels{simulation.params().h};
    sph::Particles particles;
    sph::CellGrid grid;
    sph::RowBands bands;
};

void BM_Density(benchmark::State& state) {
    Binned binned;
    for (auto _ : state) {
        sph::compute_density(binned.particles, binned.grid, binned.kernels, binned.simulation.mass(), binned.bands);
        benchmark::DoNotOptimize(binned.particles.rho.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(binned.particles.size()));
}

void BM_Forces(benchmark::State& state) {
    Binned binned;
    const auto& params = binned.simulation.params();
    std::vector<double> volume;
    sph::compute_pressure(binned.particles, params.k, params.rho0, binned.simulation.mass(), volume);
    sph::Accelerations accelerations(binned.simulation.scene());
    const std::vector<double> no_pressure_terms;
    const sph::PairInputs inputs{volume, no_pressure_terms, binned.simulation.mass()};
    for (auto _ : state) {
        accelerations.compute(binned.particles, binned.bands, inputs);
        benchmark::DoNotOptimize(binned.particles.ax.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(binned.particles.size()));
}

void BM_Step(benchmark::State& state) {
    auto& simulation = developed().simulation;
    const auto before = simulation.timers().seconds();
    for (auto _ : state) simulation.step();
    state.SetItemsProcessed(state.iterations() * static_cast<long>(simulation.global_count()));
    state.counters["particles"] = static_cast<double>(simulation.global_count());
    const auto& names = simulation.timers().names();
    for (std::size_t s = 0; s < names.size(); ++s) state.counters[names[s]] = (simulation.timers().seconds()[s] - before[s]) / state.iterations() * 1e3;
}

// The same step with the second-order scheme (predicted viscous velocities, reflecting walls).
void BM_StepSecondOrder(benchmark::State& state) {
    static Developed second_order("second-order");
    auto& simulation = second_order.simulation;
    for (auto _ : state) simulation.step();
    state.SetItemsProcessed(state.iterations() * static_cast<long>(simulation.global_count()));
}

// The whole block-drop scene, T = 2 (20,000 steps, 651 particles), without file output.
void BM_BlockDropWholeRun(benchmark::State& state) {
    const sph::Scene scene = sph::load_run_config({"--case", "block-drop"}).scene;
    long particle_steps = 0;
    for (auto _ : state) {
        sph::SerialComm comm;
        sph::Simulation simulation(scene, comm);
        while (!simulation.finished()) simulation.step();
        particle_steps += static_cast<long>(simulation.global_count()) * simulation.steps_done();
    }
    state.SetItemsProcessed(particle_steps);
}

BENCHMARK(BM_GridBin)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridBinShuffled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Density)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Forces)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StepSecondOrder)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BlockDropWholeRun)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
