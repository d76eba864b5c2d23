// sph-vis: read the scene, build the simulation and its observers, run it.

#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>

#include "sph/config.hpp"
#include "sph/energy_log.hpp"
#include "sph/positions_file.hpp"
#include "sph/progress.hpp"
#include "sph/run_report.hpp"

namespace {

// Exit codes, documented in the README.
constexpr int exit_runtime_error = 1;
constexpr int exit_bad_input = 2;

sph::Observers make_observers(const sph::RunConfig& config) {
    sph::Observers observers;
    const auto& dir = config.output_dir;
    if (config.scene.outputs.energy) observers.push_back(std::make_unique<sph::EnergyLog>(dir / "energy.txt"));
    if (config.scene.outputs.positions) observers.push_back(std::make_unique<sph::PositionsFile>(dir / "output.txt"));
    observers.push_back(std::make_unique<sph::RunReport>(dir / "run.json"));
    if (!config.quiet) observers.push_back(std::make_unique<sph::Progress>(isatty(STDERR_FILENO), dir.string()));
    return observers;
}

}  // namespace

int main(int argc, char** argv) {
    sph::RunConfig config;
    try {
        config = sph::load_run_config(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const sph::ConfigError& error) {
        std::fprintf(stderr, "sph-vis: %s\n", error.what());
        return exit_bad_input;
    }
    if (config.help) {
        std::fputs(config.help_text.c_str(), stdout);
        return 0;
    }
    try {
        std::filesystem::create_directories(config.output_dir);
        sph::SerialComm comm;
        sph::Simulation simulation(config.scene, comm);
        auto observers = make_observers(config);
        sph::run_to_end(simulation, observers);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "sph-vis: %s\n", error.what());
        return exit_runtime_error;
    }
    return 0;
}
