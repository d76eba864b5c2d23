#include "sph/io/run_config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <string>

#include "sph/io/case_lookup.hpp"
#include "sph/io/checkpoint_file.hpp"
#include "sph/io/options.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/io/scene_reader.hpp"
#include "sph/io/scene_validation.hpp"

namespace sph {
namespace {

OptionTable run_options() {
    OptionTable table{"Run options (command line only)",
                      {{"help", OptionSpec::flag, "", "print this help and exit (also -h)"},
                       {"version", OptionSpec::flag, "",
                        "print the version, the commit and what the build renders and runs with, and exit"},
                       {"case", OptionSpec::value, "NAME|PATH", "scene: a name from cases/ or a path to an .ini file"},
                       {"output", OptionSpec::value, "DIR", "output folder (default: output/<scene name>)"},
                       {"quiet", OptionSpec::flag, "", "no progress line and no summary"},
                       {"progress-every", OptionSpec::value, "SECONDS",
                        "when stderr is no terminal (batch jobs, mpirun): a progress line every SECONDS of wall "
                        "time (default 10)"},
                       {"movie", OptionSpec::flag, "",
                        "assemble the frames into movie.mp4 with ffmpeg at the end (without frames in outputs: "
                        "stream them into ffmpeg as they are rendered)"},
                       {"encoders", OptionSpec::value, "N",
                        "threads that encode and write frames beside the render thread (default: the cores this "
                        "process may use, less one; at least 1)"},
                       {"threads", OptionSpec::value, "N",
                        "threads of each rank's step; the results are the same bits with any number (default: "
                        "the cores the rank may run on, shared with the other ranks on this machine that are not "
                        "bound to cores of their own; one fewer once frames or .vtp files fall behind)"},
                       {"restart", OptionSpec::value, "DIR",
                        "continue the run whose checkpoint is in DIR (its output folder), in that folder; the "
                        "scene must be the same but T may be longer"}}};
    for (const auto& name : coursework_cases()) {
        table.options.push_back({"ic-" + name, OptionSpec::flag, "", "the coursework's " + name + ": --case " + name});
    }
    return table;
}

std::filesystem::path chosen_case(const Settings& command_line) {
    std::vector<std::string> chosen;
    if (const auto it = command_line.find("case"); it != command_line.end()) chosen.push_back(it->second.front().text);
    for (const auto& name : coursework_cases()) {
        if (command_line.count("ic-" + name)) chosen.push_back(name);
    }
    if (chosen.empty()) throw ConfigError("no scene given: pass --case NAME|PATH or an --ic-* flag (see --help)");
    if (chosen.size() > 1) throw ConfigError("more than one scene given: pass only one of --case and the --ic-* flags");
    return find_case(chosen.front());
}

// A count of threads from 1 to 64, or 0 when the option is not given.
unsigned thread_count(const Settings& command_line, const std::string& option) {
    const auto given = command_line.find(option);
    if (given == command_line.end()) return 0;
    const std::string& text = given->second.front().text;
    unsigned count = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), count);
    if (error != std::errc() || end != text.data() + text.size() || count < 1 || count > 64) {
        throw ConfigError("--" + option + ": expected a whole number from 1 to 64, got '" + text + "'");
    }
    return count;
}

}  // namespace

RunConfig load_run_config(const std::vector<std::string>& given) {
    // -h, the one short option: what a user tries first.
    std::vector<std::string> args = given;
    std::replace(args.begin(), args.end(), std::string("-h"), std::string("--help"));
    const OptionTable run_table = run_options();
    const Settings command_line = parse_command_line(args, {run_table, scene_keys()});
    RunConfig config;
    if (command_line.count("version")) {
        config.version = true;
        return config;
    }
    if (command_line.count("help")) {
        config.help = true;
        config.help_text = "Usage: sph-vis --case NAME|PATH [options]\n"
                           "Smoothed particle hydrodynamics in a box with walls.\n\n" +
                           help_text({run_table, scene_keys()});
        return config;
    }
    const auto file = chosen_case(command_line);
    Settings settings = parse_case_file(file, scene_keys());
    for (const OptionSpec& key : scene_keys().options) {
        if (const auto given = command_line.find(key.name); given != command_line.end()) settings[key.name] = given->second;
    }
    config.scene = read_scene(settings, file);
    validate_scene(config.scene, [&](const std::string& key) { return origin_of(settings, key, file); });
    config.scene = with_resolved_sound_speed(config.scene);
    const auto output = command_line.find("output");
    config.output_dir = output != command_line.end() ? std::filesystem::path(output->second.front().text)
                                                     : std::filesystem::path("output") / config.scene.name;
    if (const auto restart = command_line.find("restart"); restart != command_line.end()) {
        config.restart = restart->second.front().text;
        // A run continues in its own folder, where its energies and frames so far are.
        const auto folder = output_folder_of_checkpoint(config.restart);
        if (output == command_line.end()) {
            config.output_dir = folder;
        } else {
            std::error_code error;
            if (!std::filesystem::equivalent(config.output_dir, folder, error)) {
                throw ConfigError("--output " + config.output_dir.string() + ": a restart continues in the folder of its "
                                  "checkpoint, " + folder.string());
            }
        }
    }
    config.quiet = command_line.count("quiet") > 0;
    if (const auto every = command_line.find("progress-every"); every != command_line.end()) {
        const std::string& text = every->second.front().text;
        std::size_t used = 0;
        try {
            config.progress_every = std::stod(text, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != text.size() || !(config.progress_every > 0) || !std::isfinite(config.progress_every)) {
            throw ConfigError("--progress-every: expected a number of seconds > 0, got '" + text + "'");
        }
    }
    config.movie = command_line.count("movie") > 0;
    config.encoders = thread_count(command_line, "encoders");
    config.threads = thread_count(command_line, "threads");
    return config;
}

}  // namespace sph
