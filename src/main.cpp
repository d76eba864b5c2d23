// sph-vis: read the scene, build the simulation and its observers, run it.

#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>

#include "sph/io/run_config.hpp"
#include "sph/io/energy_log.hpp"
#include "sph/parallel/mpi_comm.hpp"
#include "sph/io/positions_file.hpp"
#include "sph/io/progress.hpp"
#include "sph/io/run_report.hpp"
#include "sph/io/visual_outputs.hpp"

namespace {

// Exit codes, documented in the README.
constexpr int exit_runtime_error = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_cannot_render = 3;
constexpr int exit_unstable = 4;

sph::Observers make_observers(const sph::RunConfig& config, sph::VisualOutputs& visuals) {
    sph::Observers observers;
    const auto& dir = config.output_dir;
    if (config.scene.outputs.has(sph::Output::energy)) observers.push_back(std::make_unique<sph::EnergyLog>(dir / "energy.txt"));
    if (config.scene.outputs.has(sph::Output::positions)) observers.push_back(std::make_unique<sph::PositionsFile>(dir / "output.txt"));
    visuals.add_observers(observers);
    // After the others: it reports what they did.
    observers.push_back(std::make_unique<sph::RunReport>(dir / "run.json", visuals));
    observers.push_back(std::make_unique<sph::LimitWarning>());
    if (!config.quiet) observers.push_back(std::make_unique<sph::Progress>(isatty(STDERR_FILENO), dir.string()));
    return observers;
}

void report(const sph::Comm& comm, const char* message) {
    if (comm.size() == 1) {
        std::fprintf(stderr, "sph-vis: %s\n", message);
    } else {
        std::fprintf(stderr, "sph-vis: rank %d of %d: %s\n", comm.rank(), comm.size(), message);
    }
}

int run(sph::Comm& comm, const std::vector<std::string>& args) {
    sph::RunConfig config;
    try {
        config = sph::load_run_config(args);
    } catch (const sph::ConfigError& error) {
        // Every rank reads the same input and fails the same way; one of them says so.
        if (comm.rank() == 0) std::fprintf(stderr, "sph-vis: %s\n", error.what());
        return exit_bad_input;
    }
    if (config.help) {
        if (comm.rank() == 0) std::fputs(config.help_text.c_str(), stdout);
        return 0;
    }
    try {
        // Built before rendering is prepared or anything is written: an initial state that cannot
        // be run is bad input, said in one line.
        sph::Simulation simulation(config.scene, comm);
        const auto visuals = sph::prepare_visual_outputs(config, comm);
        sph::on_all_ranks(comm, [&] {
            if (comm.rank() == 0) std::filesystem::create_directories(config.output_dir);
        });
        auto observers = make_observers(config, *visuals);
        sph::run_to_end(simulation, observers);
    } catch (const sph::BadInitialState& bad) {
        if (*bad.what() != '\0') std::fprintf(stderr, "sph-vis: %s\n", bad.what());
        return exit_bad_input;
    } catch (const sph::ConfigError& error) {
        // Frames asked of a build that cannot make them: every rank knows, one says so.
        if (comm.rank() == 0) std::fprintf(stderr, "sph-vis: %s\n", error.what());
        return exit_bad_input;
    } catch (const sph::CannotRender& error) {
        if (comm.rank() == 0) std::fprintf(stderr, "sph-vis: %s\n", error.what());
        return exit_cannot_render;
    } catch (const sph::Unstable& unstable) {
        if (*unstable.what() != '\0') std::fprintf(stderr, "sph-vis: %s\n", unstable.what());
        return exit_unstable;
    } catch (const sph::RankFailure& failure) {
        if (*failure.what() != '\0') report(comm, failure.what());
        return exit_runtime_error;
    } catch (const std::exception& error) {
        // A failure the other ranks cannot know of: they may be waiting for this one.
        report(comm, error.what());
        if (comm.size() > 1) comm.abort(exit_runtime_error);
        return exit_runtime_error;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::unique_ptr<sph::Comm> comm;
    try {
        comm = sph::make_world_comm(argc, argv);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "sph-vis: cannot start MPI: %s\n", error.what());
        return exit_runtime_error;
    }
    return run(*comm, std::vector<std::string>(argv + 1, argv + argc));
}
