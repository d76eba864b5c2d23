#pragma once
// The command line and case-file loader. Its implementation is the only code that sees
// Boost.Program_options; everyone else gets the plain RunConfig below.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/scene.hpp"

namespace sph {

/// A bad option, case file or value: the message is one line meant for the user.
class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct RunConfig {
    Scene scene;
    std::filesystem::path output_dir;
    bool quiet = false;
    bool movie = false;  ///< --movie: run ffmpeg on the frames at the end
    bool help = false;   ///< --help was given; help_text holds what to print
    std::string help_text;
};

/// Parses the command line, reads the case file it names and applies the command-line overrides.
/// Throws ConfigError on any unknown option or key, malformed or impossible value.
RunConfig load_run_config(const std::vector<std::string>& args);

/// Checks the values a run cannot start with (h <= 0, dt <= 0, T < 0, e outside [0, 1], NaN, ...).
/// Throws ConfigError naming the key; `where(key)` says where a key's value came from ("file:line" or
/// "command line: --key"), and `where("")` names the scene's source as a whole.
void validate_scene(const Scene& scene, const std::function<std::string(const std::string&)>& where);

/// sph-study's command line: which study, and where its files come from and go.
struct StudyConfig {
    std::string study;  ///< "stability-map" or "accuracy"; empty when none was given
    std::string case_name = "dam-break";  ///< stability map: the scene
    double T = 0.25;                      ///< stability map: simulated time per run [s]
    std::filesystem::path docs, data;     ///< reports; the folder with the measured data
    bool help = false;                    ///< --help was given: print help_text
    std::string help_text;
};

/// Parses sph-study's arguments; the default folders lie below `source_dir`. Throws ConfigError on
/// an unknown option or study.
StudyConfig load_study_config(const std::vector<std::string>& args, const std::filesystem::path& source_dir);

/// Where a case name is looked up: the source tree's cases/ and the installed share folder.
std::vector<std::filesystem::path> case_search_path();

}  // namespace sph
