#pragma once
// What sph-vis is asked to do: the scene (a case file with command-line overrides) and the run's
// own options.

#include <filesystem>
#include <string>
#include <vector>

#include "sph/data/scene.hpp"
#include "sph/io/config_error.hpp"

namespace sph {

struct RunConfig {
    Scene scene;
    std::filesystem::path output_dir;
    bool quiet = false;
    double progress_every = 10.0;  ///< --progress-every: seconds between progress lines off a terminal
    bool movie = false;  ///< --movie: run ffmpeg on the frames at the end
    /// --encoders: threads that encode and write frames; 0: the cores this process may use, less one.
    unsigned encoders = 0;
    /// --threads: threads of each rank's step; 0: default_threads (thread_shares.hpp).
    unsigned threads = 0;
    /// --restart: the checkpoint (file, checkpoint/ folder or output folder) to continue from.
    std::filesystem::path restart;
    bool version = false;  ///< --version was given: nothing else is read
    bool help = false;   ///< --help was given; help_text holds what to print
    std::string help_text;
};

/// Parses the command line, reads the case file it names and applies the command-line overrides:
/// a key given on the command line replaces the file's. Throws ConfigError on any unknown option
/// or key, malformed or impossible value.
RunConfig load_run_config(const std::vector<std::string>& args);

}  // namespace sph
