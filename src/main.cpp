// sph-vis: read the scene, build the simulation and its observers, run it.

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <optional>

#include "sph/io/checkpoint_file.hpp"
#include "sph/io/run_config.hpp"
#include "sph/io/line_log.hpp"
#include "sph/io/exclusion_log.hpp"
#include "sph/io/number_format.hpp"
#include "sph/io/output_lock.hpp"
#include "sph/parallel/mpi_comm.hpp"
#include "sph/io/positions_file.hpp"
#include "sph/io/progress.hpp"
#include "sph/io/run_estimate.hpp"
#include "sph/io/run_report.hpp"
#include "sph/io/stop_signals.hpp"
#include "sph/io/text.hpp"
#include "sph/io/visual_outputs.hpp"
#include "sph_commit.hpp"

namespace {

// Exit codes, documented in the README.
constexpr int exit_runtime_error = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_cannot_render = 3;
constexpr int exit_unstable = 4;
constexpr int exit_interrupted = 5;

// The checkpoint a restart continues from, checked against the scene it is asked to continue.
sph::Checkpoint read_restart(const sph::RunConfig& config, std::filesystem::path& file) {
    sph::Checkpoint checkpoint = sph::read_checkpoint(config.restart, &file);
    if (const auto difference = sph::scene_difference(checkpoint, config.scene); !difference.empty()) {
        throw sph::ConfigError(file.string() + ": written for another scene (" + difference + ")");
    }
    if (checkpoint.state.particles.size() == 0) throw sph::ConfigError(file.string() + ": holds no particles");
    const double time = checkpoint.state.stepping.clock.time;
    if (time > config.scene.params.T * (1 + 1e-12)) {
        throw sph::ConfigError("T = " + sph::shortest_number(config.scene.params.T) +
                               " s: before the time of the checkpoint, t = " + sph::shortest_number(time) + " s (" +
                               file.string() + ")");
    }
    return checkpoint;
}

void report(const sph::Comm& comm, const char* message) {
    if (comm.size() == 1) {
        std::fprintf(stderr, "sph-vis: %s\n", message);
    } else {
        std::fprintf(stderr, "sph-vis: rank %d of %d: %s\n", comm.rank(), comm.size(), message);
    }
}

// What this program is, for --version and run.json.
sph::Provenance provenance(const std::vector<std::string>& args) {
    char host[256] = "";
    if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
    return {SPH_VERSION, SPH_COMMIT, SPH_BUILD_TYPE, sph::visual_outputs_build(), sph::mpi_library(), args, host};
}

sph::Observers make_observers(const sph::RunConfig& config, sph::VisualOutputs& visuals,
                              const std::filesystem::path& restarted_from, const std::vector<std::string>& args) {
    sph::Observers observers;
    const auto& dir = config.output_dir;
    if (config.scene.outputs.has(sph::Output::energy)) observers.push_back(sph::energy_log(dir / "energy.txt"));
    if (config.scene.outputs.has(sph::Output::diagnostics)) observers.push_back(sph::diagnostics_log(dir / "diagnostics.csv"));
    if (config.scene.outputs.has(sph::Output::positions)) observers.push_back(std::make_unique<sph::PositionsFile>(dir / "output.txt"));
    if (config.scene.exclude) observers.push_back(std::make_unique<sph::ExclusionLog>(dir / "excluded.txt"));
    visuals.add_observers(observers);
    // After the others: it reports what they did.
    observers.push_back(std::make_unique<sph::RunReport>(dir / "run.json", visuals, provenance(args), restarted_from));
    observers.push_back(std::make_unique<sph::LimitWarning>());
    observers.push_back(std::make_unique<sph::LongRunNote>());
    if (!config.quiet) {
        observers.push_back(std::make_unique<sph::Progress>(isatty(STDERR_FILENO), config.progress_every, dir.string()));
    }
    return observers;
}

// Runs `read` (of the command line, a case file, a checkpoint) on every rank. Reading can fail on
// one rank alone (a file that one node cannot see), so the ranks agree on the outcome before any
// collective that a failed rank would miss. Returns false on every rank when it failed on any,
// said once: by rank 0 if it failed, else by the first rank that did.
template <typename Read>
bool read_on_every_rank(sph::Comm& comm, Read&& read) {
    std::string error;
    try {
        read();
    } catch (const sph::ConfigError& failure) {
        error = failure.what();
    }
    const bool failed_here = !error.empty();
    if (comm.size() == 1) {
        if (failed_here) std::fprintf(stderr, "sph-vis: %s\n", error.c_str());
        return !failed_here;
    }
    // Whether any rank failed, and the lowest that did (as the largest of minus the rank).
    double outcome[] = {failed_here ? 1.0 : 0.0, failed_here ? -static_cast<double>(comm.rank()) : -1e9};
    comm.max_all(outcome);
    if (outcome[0] == 0.0) return true;
    if (comm.rank() == static_cast<int>(-outcome[1])) {
        if (comm.rank() == 0) {
            std::fprintf(stderr, "sph-vis: %s\n", error.c_str());
        } else {
            report(comm, error.c_str());
        }
    }
    return false;
}

int run(sph::Comm& comm, const std::vector<std::string>& args) {
    sph::RunConfig config;
    if (!read_on_every_rank(comm, [&] { config = sph::load_run_config(args); })) return exit_bad_input;
    if (config.version) {
        if (comm.rank() == 0) {
            const sph::Provenance program = provenance({});
            std::printf("sph-vis %s (commit %s, %s build)\n%s\n%s\n", program.version.c_str(), program.commit.c_str(),
                        program.build_type.c_str(), program.rendering.c_str(), program.mpi.c_str());
        }
        return 0;
    }
    if (config.help) {
        if (comm.rank() == 0) std::fputs(config.help_text.c_str(), stdout);
        return 0;
    }
    // Before anything is allocated: a run that cannot fit here is bad input, said with the estimate.
    const int ranks_here = comm.ranks_on_this_machine();
    const auto estimate = sph::estimate_run(config.scene, comm.size(), ranks_here);
    if (!read_on_every_rank(comm, [&] { sph::check_resources(estimate, config.output_dir, comm.rank() == 0); })) {
        return exit_bad_input;
    }
    if (const std::string note = sph::long_run_note(estimate); !note.empty() && comm.rank() == 0) {
        std::fprintf(stderr, "sph-vis: note: %s\n", note.c_str());
    }
    try {
        // Built before rendering is prepared or anything is written: an initial state that cannot
        // be run is bad input, said in one line.
        const unsigned threads = config.threads > 0 ? config.threads : sph::default_threads(ranks_here);
        sph::Simulation simulation(config.scene, comm, {.threads = threads});
        std::filesystem::path restart_file;
        std::optional<sph::Checkpoint> restart;
        if (!config.restart.empty() &&
            !read_on_every_rank(comm, [&] { restart = read_restart(config, restart_file); })) {
            return exit_bad_input;
        }
        const auto visuals = sph::prepare_visual_outputs(config, comm);
        // Frames and .vtp files are made beside the solver, on the cores it leaves. A run that
        // makes them seldom (a large scene) leaves the output idle most of the time: the solver
        // keeps every core. Once the output falls behind (frames often, a small scene) it gets a
        // core of its own for the rest of the run.
        if (config.threads == 0 && threads > 1) {
            visuals->when_output_falls_behind([&simulation, threads] { simulation.set_threads(threads - 1); });
        }
        // The folder, and a lock on it before anything in it is cleared or written: one run per
        // folder. A folder another run holds is bad input, refused on every rank.
        std::unique_ptr<sph::OutputLock> lock;
        std::string busy;
        sph::on_all_ranks(comm, [&] {
            if (comm.rank() != 0) return;
            std::filesystem::create_directories(config.output_dir);
            try {
                lock = std::make_unique<sph::OutputLock>(config.output_dir);
            } catch (const sph::ConfigError& error) {
                busy = error.what();
            }
        });
        if (comm.size() == 1 ? !busy.empty() : comm.any(!busy.empty())) throw sph::ConfigError(busy);
        if (restart) simulation.resume(restart->state);
        auto observers = make_observers(config, *visuals, restart_file, args);
        sph::RunControl control;
        control.checkpoint_every = config.scene.checkpoint_every;
        control.write_checkpoint = [&](const sph::Simulation& state, const sph::NamedValues& observer_states) {
            sph::Checkpoint checkpoint{{}, state.whole_state(), {}};  // collective
            if (comm.rank() != 0) return;
            checkpoint.scene = sph::scene_fingerprint(config.scene);
            checkpoint.observers = observer_states;
            sph::write_checkpoint(sph::checkpoint_file(config.output_dir), checkpoint);
        };
        if (restart) control.resumed = &restart->observers;
        control.stop_wanted = [] { return sph::stop_signal() != 0; };
        sph::run_to_end(simulation, observers, control);
    } catch (const sph::Interrupted& stopped) {
        if (comm.rank() == 0) {
            std::fprintf(stderr, "sph-vis: %s; continue with --restart %s\n", stopped.what(),
                         sph::shell_quoted(config.output_dir.string()).c_str());
        }
        return exit_interrupted;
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
        if (*failure.what() != '\0') {
            std::string line = failure.what();
            if (failure.checkpoint_kept) {
                line += "; the state the run reached is in checkpoint/: continue with --restart " +
                        sph::shell_quoted(config.output_dir.string());
            }
            report(comm, line.c_str());
        }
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
    sph::catch_stop_signals();
    const int code = run(*comm, std::vector<std::string>(argv + 1, argv + argc));
    comm.reset();
    if (sph::display_lost_during_run()) {
        std::fflush(nullptr);
        _exit(code);
    }
    return code;
}
