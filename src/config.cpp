// The only translation unit that uses Boost.Program_options: command line and case files share one
// set of option names, so `--T 0.5` on the command line overrides `T = 2` in the file. sph-study's
// few options are read here too.

#include "sph/config.hpp"

#include "sph/initial_conditions.hpp"

#include <boost/program_options.hpp>

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace po = boost::program_options;

namespace sph {
namespace {

// Where a key's value came from, for error messages: "file:line" or "command line: --key".
using Where = std::function<std::string(const std::string&)>;

// The coursework's own selectors: --ic-<name> picks cases/<name>.ini.
const std::vector<std::string> coursework_cases = {
    "dam-break", "block-drop", "droplet", "one-particle", "two-particles", "three-particles", "four-particles",
};

// What each scene key expects, for error messages.
const std::map<std::string, std::string> expected_value = {
    {"k", "a number"},
    {"rho0", "a number"},
    {"mu", "a number"},
    {"g", "a number"},
    {"h", "a number"},
    {"e", "a number"},
    {"dt", "a number"},
    {"T", "a number"},
    {"spacing", "a number"},
    {"noise", "a number"},
    {"seed", "a non-negative integer"},
    {"walls", "clamp, approach or none"},
    {"dt-mode", "fixed or adaptive"},
    {"dt-max", "a number"},
    {"scheme", "coursework or second-order"},
    {"blow-up-speed", "a number"},
    {"blow-up-density", "a number"},
    {"terms", "a list of pressure, viscosity, gravity"},
    {"outputs", "a list of energy, positions, energy-plot, vtp, frames"},
    {"frame-every", "a whole number of steps"},
    {"color-by", "speed, density or pressure"},
    {"frame-size", "WIDTHxHEIGHT in pixels, like 1024x1024"},
    {"refresh-energy-plot", "true or false"},
};

std::string format_default(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

po::options_description scene_options() {
    const ModelParams defaults;
    po::options_description scene("Scene keys (case file or command line)");
    // clang-format off
    scene.add_options()
        ("name", po::value<std::string>(), "scene name (default: the case file's name)")
        ("k", po::value<double>(), ("gas constant [m^2/s^2] (" + format_default(defaults.k) + ")").c_str())
        ("rho0", po::value<double>(), ("resting density [kg/m^3] (" + format_default(defaults.rho0) + ")").c_str())
        ("mu", po::value<double>(), ("viscosity [Pa s] (" + format_default(defaults.mu) + ")").c_str())
        ("g", po::value<double>(), ("gravity, towards -y [m/s^2] (" + format_default(defaults.g) + ")").c_str())
        ("h", po::value<double>(), ("kernel radius [m] (" + format_default(defaults.h) + ")").c_str())
        ("e", po::value<double>(), ("coefficient of restitution (" + format_default(defaults.e) + ")").c_str())
        ("dt", po::value<double>(), ("time step [s] (" + format_default(defaults.dt) + ")").c_str())
        ("T", po::value<double>(), ("total time [s] (" + format_default(defaults.T) + ")").c_str())
        ("dt-mode", po::value<std::string>(),
            "fixed (default): dt as given; adaptive: from the stability limits, dt is then the output interval")
        ("dt-max", po::value<double>(), "adaptive mode: largest step [s] (default: dt)")
        ("scheme", po::value<std::string>(),
            "coursework (default, model.md) or second-order (predicted viscous velocities, reflecting walls)")
        ("blow-up-speed", po::value<double>(),
            ("stop when a speed exceeds this many times the reference speed: sqrt(k), at least the speed "
             "of a fall across the box, the initial speed or 1 m/s (" +
             format_default(Stepping{}.blow_up_speed) + "; inf: never)").c_str())
        ("blow-up-density", po::value<double>(),
            ("stop when a density exceeds this many times rho0 (" + format_default(Stepping{}.blow_up_density) +
             "; inf: never)").c_str())
        ("walls", po::value<std::string>(), "clamp (default), approach or none")
        ("terms", po::value<std::vector<std::string>>()->multitoken(),
            "force terms: pressure viscosity gravity (default: all three)")
        ("point", po::value<std::vector<std::string>>()->multitoken(),
            "a particle at X Y [m]; a coordinate may be the word h (repeatable)")
        ("block", po::value<std::vector<std::string>>()->multitoken(),
            "grid block X0 X1 Y0 Y1 [m] (repeatable)")
        ("disc", po::value<std::vector<std::string>>()->multitoken(),
            "grid disc CX CY R [m] (repeatable)")
        ("spacing", po::value<double>(), "grid spacing [m] (default: h)")
        ("noise", po::value<double>(), "initial noise amplitude, fraction of the spacing (0)")
        ("seed", po::value<std::string>(), "seed of the initial noise, a whole number >= 0 (0)")
        ("velocity", po::value<std::vector<std::string>>()->multitoken(), "initial velocity VX VY [m/s] (0 0)")
        ("outputs", po::value<std::vector<std::string>>()->multitoken(),
            "files to write: energy positions energy-plot vtp frames (default: all)")
        ("frame-every", po::value<long>(), "steps between frames and .vtp files; 0: none (0)")
        ("color-by", po::value<std::string>(), "frame colours: speed, density or pressure (speed)")
        ("color-range", po::value<std::vector<std::string>>()->multitoken(),
            "colour range LO HI in the field's units (default: from the scene)")
        ("frame-size", po::value<std::string>(), "frame size WIDTHxHEIGHT in pixels (1024x1024)")
        ("refresh-energy-plot", po::value<bool>(), "redraw energy.png at every frame (false)");
    // clang-format on
    return scene;
}

po::options_description command_line_options() {
    po::options_description cli("Run options (command line only)");
    // clang-format off
    cli.add_options()
        ("help", "print this help and exit")
        ("case", po::value<std::string>(), "scene: a name from cases/ or a path to an .ini file")
        ("output", po::value<std::string>(), "output folder (default: output/<scene name>)")
        ("quiet", po::bool_switch(), "no progress line and no summary")
        ("movie", po::bool_switch(), "assemble the frames into movie.mp4 with ffmpeg at the end");
    // clang-format on
    for (const auto& name : coursework_cases) {
        cli.add_options()(("ic-" + name).c_str(), po::bool_switch(), ("same as --case " + name).c_str());
    }
    return cli;
}

// The first line of a case file that sets `key`, for error messages ("file:line: ...").
std::string locate_key(const std::filesystem::path& file, const std::string& key) {
    std::ifstream in(file);
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        const auto first = line.find_first_not_of(" \t");
        if (first == std::string::npos) continue;
        const auto eq = line.find('=', first);
        auto name = line.substr(first, eq == std::string::npos ? std::string::npos : eq - first);
        name.erase(name.find_last_not_of(" \t") + 1);
        if (name == key) return file.string() + ":" + std::to_string(number);
    }
    return file.string();
}

std::string strip_dashes(std::string name) {
    while (!name.empty() && name.front() == '-') name.erase(name.begin());
    return name;
}

// Turns Boost's exceptions into one line that names where the problem is and what was expected.
[[noreturn]] void rethrow_as_config_error(const po::error& error, const std::string& origin,
                                          const std::filesystem::path& file) {
    std::string key;
    if (const auto* with_name = dynamic_cast<const po::error_with_option_name*>(&error)) {
        key = strip_dashes(with_name->get_option_name());
    }
    const std::string where = (!file.empty() && !key.empty()) ? locate_key(file, key) : origin;
    if (dynamic_cast<const po::unknown_option*>(&error)) {
        throw ConfigError(where + ": unknown " + (file.empty() ? "option '--" : "key '") + key + "'");
    }
    if (dynamic_cast<const po::invalid_option_value*>(&error)) {
        const auto it = expected_value.find(key);
        throw ConfigError(where + ": " + error.what() +
                          (it != expected_value.end() ? " (expected " + it->second + ")" : ""));
    }
    throw ConfigError(where + ": " + error.what());
}

std::filesystem::path find_case(const std::string& name) {
    // A name with an extension is a file; others (also "stiff/stiff-fluid") are looked up in
    // the case folders first.
    const std::filesystem::path given(name);
    if (given.has_extension()) {
        if (std::filesystem::is_regular_file(given)) return given;
        throw ConfigError("--case " + name + ": no such file");
    }
    if (name.find('/') != std::string::npos && std::filesystem::is_regular_file(given)) return given;
    std::string looked;
    for (const auto& dir : case_search_path()) {
        const auto candidate = dir / (name + ".ini");
        if (std::filesystem::is_regular_file(candidate)) return candidate;
        looked += (looked.empty() ? "" : ", ") + dir.string();
    }
    throw ConfigError("--case " + name + ": no scene of that name (looked in " + looked + ")");
}

std::filesystem::path chosen_case(const po::variables_map& vm) {
    std::vector<std::string> chosen;
    if (vm.count("case")) chosen.push_back(vm["case"].as<std::string>());
    for (const auto& name : coursework_cases) {
        if (vm["ic-" + name].as<bool>()) chosen.push_back(name);
    }
    if (chosen.empty()) throw ConfigError("no scene given: pass --case NAME|PATH or an --ic-* flag (see --help)");
    if (chosen.size() > 1) throw ConfigError("more than one scene given: pass only one of --case and the --ic-* flags");
    return find_case(chosen.front());
}

// Multi-token keys arrive as several tokens (command line) or one spaced string (file): split both.
std::vector<std::string> tokens_of(const po::variables_map& vm, const std::string& key) {
    std::vector<std::string> tokens;
    if (!vm.count(key)) return tokens;
    for (const auto& value : vm[key].as<std::vector<std::string>>()) {
        std::istringstream words(value);
        for (std::string word; words >> word;) tokens.push_back(word);
    }
    return tokens;
}

double parse_coordinate(const std::string& token, double h, const std::string& key, const std::string& origin) {
    if (token == "h") return h;
    std::size_t used = 0;
    double value = 0.0;
    try {
        value = std::stod(token, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != token.size()) {
        throw ConfigError(origin + ": key '" + key + "': '" + token + "' is not a number");
    }
    return value;
}

// Groups the tokens of `key` into tuples of `arity` numbers.
std::vector<std::vector<double>> tuples_of(const po::variables_map& vm, const std::string& key, std::size_t arity,
                                           double h, const std::string& origin) {
    const auto tokens = tokens_of(vm, key);
    if (tokens.size() % arity != 0) {
        throw ConfigError(origin + ": key '" + key + "': expected groups of " + std::to_string(arity) +
                          " numbers, got " + std::to_string(tokens.size()));
    }
    std::vector<std::vector<double>> tuples;
    for (std::size_t i = 0; i < tokens.size(); i += arity) {
        std::vector<double> tuple;
        for (std::size_t j = 0; j < arity; ++j) tuple.push_back(parse_coordinate(tokens[i + j], h, key, origin));
        tuples.push_back(tuple);
    }
    return tuples;
}

void read_terms(const po::variables_map& vm, Terms& terms, const std::string& origin) {
    if (!vm.count("terms")) return;
    terms = Terms{false, false, false};
    for (const auto& term : tokens_of(vm, "terms")) {
        if (term == "pressure")
            terms.pressure = true;
        else if (term == "viscosity")
            terms.viscosity = true;
        else if (term == "gravity")
            terms.gravity = true;
        else
            throw ConfigError(origin + ": key 'terms': unknown term '" + term +
                              "' (expected pressure, viscosity, gravity)");
    }
}

void read_outputs(const po::variables_map& vm, Outputs& outputs, const std::string& origin) {
    if (!vm.count("outputs")) return;
    outputs = Outputs{false, false, false, false, false};
    const std::pair<const char*, bool*> names[] = {{"energy", &outputs.energy},
                                                   {"positions", &outputs.positions},
                                                   {"energy-plot", &outputs.energy_plot},
                                                   {"vtp", &outputs.vtp},
                                                   {"frames", &outputs.frames}};
    for (const auto& word : tokens_of(vm, "outputs")) {
        bool known = false;
        for (const auto& [name, flag] : names) {
            if (word == name) known = *flag = true;
        }
        if (!known) {
            throw ConfigError(origin + ": key 'outputs': unknown output '" + word +
                              "' (expected energy, positions, energy-plot, vtp, frames)");
        }
    }
}

void read_visuals(const po::variables_map& vm, Visuals& visuals, double h, const Where& where) {
    if (vm.count("frame-every")) visuals.frame_every = vm["frame-every"].as<long>();
    if (vm.count("color-by")) {
        const std::string field = vm["color-by"].as<std::string>();
        if (field == "speed")
            visuals.color_by = ColorField::speed;
        else if (field == "density")
            visuals.color_by = ColorField::density;
        else if (field == "pressure")
            visuals.color_by = ColorField::pressure;
        else
            throw ConfigError(where("color-by") + ": key 'color-by': '" + field +
                              "' is not one of speed, density, pressure");
    }
    const auto range = tuples_of(vm, "color-range", 2, h, where("color-range"));
    if (range.size() > 1) throw ConfigError(where("color-range") + ": key 'color-range': expected one pair LO HI");
    if (range.size() == 1) visuals.color_range = {range[0][0], range[0][1]};
    if (vm.count("frame-size")) {
        const std::string text = vm["frame-size"].as<std::string>();
        int width = 0, height = 0;
        char separator = 0, extra = 0;
        std::istringstream in(text);
        if (!(in >> width >> separator >> height) || separator != 'x' || (in >> extra)) {
            throw ConfigError(where("frame-size") + ": key 'frame-size': '" + text +
                              "' is not WIDTHxHEIGHT (like 1024x1024)");
        }
        visuals.width = width;
        visuals.height = height;
    }
    if (vm.count("refresh-energy-plot")) visuals.refresh_energy_plot = vm["refresh-energy-plot"].as<bool>();
}

WallMode parse_walls(const std::string& text, const std::string& origin) {
    if (text == "clamp") return WallMode::clamp;
    if (text == "approach") return WallMode::approach;
    if (text == "none") return WallMode::none;
    throw ConfigError(origin + ": key 'walls': '" + text + "' is not one of clamp, approach, none");
}

Scene scene_from(const po::variables_map& vm, const std::filesystem::path& file, const Where& where) {
    Scene scene;
    scene.source_file = file.string();
    scene.name = vm.count("name") ? vm["name"].as<std::string>() : file.stem().string();
    auto& p = scene.params;
    const std::pair<const char*, double*> numbers[] = {
        {"k", &p.k},
        {"rho0", &p.rho0},
        {"mu", &p.mu},
        {"g", &p.g},
        {"h", &p.h},
        {"e", &p.e},
        {"dt", &p.dt},
        {"T", &p.T},
        {"spacing", &scene.particles.spacing},
        {"noise", &scene.particles.noise},
        {"dt-max", &scene.stepping.dt_max},
        {"blow-up-speed", &scene.stepping.blow_up_speed},
        {"blow-up-density", &scene.stepping.blow_up_density},
    };
    for (const auto& [key, target] : numbers) {
        if (vm.count(key)) *target = vm[key].as<double>();
    }
    if (vm.count("seed")) {
        // Read by hand: a plain unsigned conversion would take "-1" and wrap it to 2^64 - 1.
        const std::string text = vm["seed"].as<std::string>();
        std::size_t used = 0;
        std::uint64_t seed = 0;
        try {
            if (!text.empty() && std::isdigit(static_cast<unsigned char>(text[0]))) seed = std::stoull(text, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != text.size()) {
            throw ConfigError(where("seed") + ": key 'seed': '" + text + "' is not a whole number >= 0");
        }
        scene.particles.seed = seed;
    }
    if (vm.count("walls")) scene.walls = parse_walls(vm["walls"].as<std::string>(), where("walls"));
    if (vm.count("dt-mode")) {
        const std::string text = vm["dt-mode"].as<std::string>();
        if (text != "fixed" && text != "adaptive") {
            throw ConfigError(where("dt-mode") + ": key 'dt-mode': '" + text + "' is not one of fixed, adaptive");
        }
        scene.stepping.mode = text == "fixed" ? DtMode::fixed : DtMode::adaptive;
    }
    if (vm.count("scheme")) {
        const std::string text = vm["scheme"].as<std::string>();
        if (text != "coursework" && text != "second-order") {
            throw ConfigError(where("scheme") + ": key 'scheme': '" + text +
                              "' is not one of coursework, second-order");
        }
        scene.stepping.scheme = text == "coursework" ? Scheme::coursework : Scheme::second_order;
    }
    read_terms(vm, scene.terms, where("terms"));
    read_outputs(vm, scene.outputs, where("outputs"));
    read_visuals(vm, scene.visuals, p.h, where);

    for (const auto& t : tuples_of(vm, "point", 2, p.h, where("point"))) scene.particles.points.push_back({t[0], t[1]});
    for (const auto& t : tuples_of(vm, "block", 4, p.h, where("block")))
        scene.particles.blocks.push_back({t[0], t[1], t[2], t[3]});
    for (const auto& t : tuples_of(vm, "disc", 3, p.h, where("disc"))) scene.particles.discs.push_back({t[0], t[1], t[2]});
    const auto velocity = tuples_of(vm, "velocity", 2, p.h, where("velocity"));
    if (velocity.size() > 1) throw ConfigError(where("velocity") + ": key 'velocity': expected one pair VX VY");
    if (velocity.size() == 1) scene.particles.velocity = {velocity[0][0], velocity[0][1]};
    return scene;
}

}  // namespace

StudyConfig load_study_config(const std::vector<std::string>& args, const std::filesystem::path& source_dir) {
    StudyConfig config;
    po::options_description options("Usage: sph-study stability-map|accuracy [options]");
    // clang-format off
    options.add_options()
        ("help", "print this help")
        ("study", po::value<std::string>(), "stability-map or accuracy")
        ("case", po::value<std::string>()->default_value(config.case_name), "stability map: the scene")
        ("T", po::value<double>()->default_value(config.T), "stability map: simulated time per run [s]")
        ("docs", po::value<std::string>()->default_value((source_dir / "docs").string()), "where the reports go")
        ("data", po::value<std::string>()->default_value((source_dir / "tests" / "data").string()),
            "accuracy: the folder with martin_moyce_1952_surge_front.csv");
    // clang-format on
    po::positional_options_description positional;
    positional.add("study", 1);
    po::variables_map vm;
    try {
        po::store(po::command_line_parser(args).options(options).positional(positional).run(), vm);
        po::notify(vm);
    } catch (const po::error& error) {
        throw ConfigError(error.what());
    }
    std::ostringstream help;
    help << options;
    config.help_text = help.str();
    config.help = vm.count("help") > 0;
    if (vm.count("study")) config.study = vm["study"].as<std::string>();
    if (!config.study.empty() && config.study != "stability-map" && config.study != "accuracy") {
        throw ConfigError("'" + config.study + "' is not a study (expected stability-map or accuracy)");
    }
    config.case_name = vm["case"].as<std::string>();
    config.T = vm["T"].as<double>();
    config.docs = vm["docs"].as<std::string>();
    config.data = vm["data"].as<std::string>();
    return config;
}

std::vector<std::filesystem::path> case_search_path() {
    return {SPH_SOURCE_CASES_DIR, SPH_INSTALLED_CASES_DIR};
}

void validate_scene(const Scene& scene, const std::function<std::string(const std::string&)>& where) {
    const auto& p = scene.params;
    const std::string origin = where("");
    const auto require = [&](bool ok, const std::string& key, double value, const std::string& expected) {
        if (!ok) {
            std::ostringstream message;
            message << where(key) << ": " << key << " = " << value << " is impossible (expected " << expected << ")";
            throw ConfigError(message.str());
        }
    };
    for (const auto& [key, value] : {std::pair{"k", p.k},
                                     {"rho0", p.rho0},
                                     {"mu", p.mu},
                                     {"g", p.g},
                                     {"h", p.h},
                                     {"e", p.e},
                                     {"dt", p.dt},
                                     {"T", p.T},
                                     {"spacing", scene.particles.spacing},
                                     {"noise", scene.particles.noise},
                                     {"dt-max", scene.stepping.dt_max}}) {
        require(std::isfinite(value), key, value, "a finite number");
    }
    // Below 1e-5 m the box would have more than 10^5 cells a side: beyond what a run here can hold.
    require(p.h >= 1e-5 && p.h < 0.5, "h", p.h, "1e-5 <= h < 0.5 [m], the box is 1 m wide");
    require(p.dt > 0, "dt", p.dt, "dt > 0");
    require(p.T >= 0, "T", p.T, "T >= 0");
    require(scene.stepping.blow_up_speed > 0, "blow-up-speed", scene.stepping.blow_up_speed, "a factor > 0, or inf");
    require(scene.stepping.blow_up_density > 1, "blow-up-density", scene.stepping.blow_up_density,
            "a factor > 1, or inf");
    require(scene.stepping.dt_max >= 0, "dt-max", scene.stepping.dt_max, "dt-max > 0 [s], or 0 for dt");
    require(p.T / p.dt < 1e12, "T", p.T, "T / dt below 1e12 steps");
    require(p.e >= 0 && p.e <= 1, "e", p.e, "0 <= e <= 1");
    require(p.k >= 0, "k", p.k, "k >= 0");
    require(p.rho0 > 0, "rho0", p.rho0, "rho0 > 0");
    require(p.mu >= 0, "mu", p.mu, "mu >= 0");
    require(scene.particles.spacing == 0 || scene.particles.spacing >= 1e-6, "spacing", scene.particles.spacing,
            "spacing >= 1e-6 [m], or 0 for h");
    require(scene.particles.noise >= 0 && scene.particles.noise < 0.5, "noise", scene.particles.noise,
            "0 <= noise < 0.5");
    for (const auto& [x, y] : scene.particles.points) {
        if (!(x >= 0 && x <= 1 && y >= 0 && y <= 1)) {
            std::ostringstream message;
            message << origin << ": point (" << x << ", " << y << ") lies outside the box [0, 1] x [0, 1]";
            throw ConfigError(message.str());
        }
    }
    for (const auto& b : scene.particles.blocks) {
        if (!(std::isfinite(b.x0 + b.x1 + b.y0 + b.y1) && b.x0 <= b.x1 && b.y0 <= b.y1)) {
            throw ConfigError(origin + ": block needs finite X0 <= X1 and Y0 <= Y1");
        }
    }
    for (const auto& d : scene.particles.discs) {
        if (!(std::isfinite(d.cx + d.cy + d.r) && d.r >= 0 && d.r <= 1)) {
            throw ConfigError(where("disc") + ": disc needs a finite radius 0 <= R <= 1 [m]");
        }
        if (!(d.cx >= 0 && d.cx <= 1 && d.cy >= 0 && d.cy <= 1)) {
            throw ConfigError(where("disc") + ": disc centre lies outside the box [0, 1] x [0, 1]");
        }
    }
    // A bound on the particles the grids would make, checked before any is made.
    const double spacing = scene.particles.spacing > 0 ? scene.particles.spacing : p.h;
    double estimate = static_cast<double>(scene.particles.points.size());
    for (const auto& b : scene.particles.blocks) {
        const double width = std::max(0.0, std::min(b.x1, 1.0) - std::max(b.x0, 0.0));
        const double height = std::max(0.0, std::min(b.y1, 1.0) - std::max(b.y0, 0.0));
        estimate += (width / spacing + 1) * (height / spacing + 1);
    }
    for (const auto& d : scene.particles.discs) estimate += 3.2 * (d.r / spacing + 1) * (d.r / spacing + 1);
    if (estimate > 5e7) {
        std::ostringstream message;
        message << where("") << ": the scene would hold about " << estimate
                << " particles (at most 5e7): use a larger spacing or h";
        throw ConfigError(message.str());
    }
    for (const double v : scene.particles.velocity) require(std::isfinite(v), "velocity", v, "finite numbers");
    const Visuals& v = scene.visuals;
    require(v.frame_every >= 0, "frame-every", static_cast<double>(v.frame_every), "0 (none) or more steps");
    require(v.width >= 16 && v.width <= 8192, "frame-size", v.width, "a width of 16 to 8192 pixels");
    require(v.height >= 16 && v.height <= 8192, "frame-size", v.height, "a height of 16 to 8192 pixels");
    for (const double c : v.color_range) require(std::isfinite(c), "color-range", c, "finite numbers");
    if (v.color_range[0] > v.color_range[1]) {
        throw ConfigError(where("color-range") + ": color-range needs LO <= HI");
    }
    if (scene.particles.points.empty() && scene.particles.blocks.empty() && scene.particles.discs.empty()) {
        throw ConfigError(origin + ": the scene has no particles (give point, block or disc)");
    }
}

RunConfig load_run_config(const std::vector<std::string>& args) {
    RunConfig config;
    po::options_description all;
    all.add(command_line_options()).add(scene_options());

    po::variables_map vm;
    // No guessing of abbreviated options: --m must not silently mean --mu.
    const int style = po::command_line_style::unix_style & ~po::command_line_style::allow_guessing &
                      ~po::command_line_style::allow_short;
    try {
        po::store(po::command_line_parser(args).options(all).style(style).run(), vm);
    } catch (const po::error& error) {
        rethrow_as_config_error(error, "command line", {});
    }
    if (vm.count("help")) {
        std::ostringstream help;
        help << "Usage: sph-vis --case NAME|PATH [options]\n"
                "Smoothed particle hydrodynamics in a 1 m x 1 m box with walls.\n\n"
             << all;
        config.help = true;
        config.help_text = help.str();
        return config;
    }

    const auto file = chosen_case(vm);
    std::set<std::string> set_on_command_line;
    for (const auto& [key, value] : vm) {
        if (!value.defaulted()) set_on_command_line.insert(key);
    }
    std::ifstream in(file);
    if (!in) throw ConfigError(file.string() + ": cannot be read");
    try {
        po::store(po::parse_config_file(in, scene_options(), /*allow_unregistered=*/false), vm);
        po::notify(vm);
    } catch (const po::error& error) {
        rethrow_as_config_error(error, file.string(), file);
    }

    const Where where = [&](const std::string& key) {
        if (set_on_command_line.count(key)) return "command line: --" + key;
        return key.empty() ? file.string() : locate_key(file, key);
    };
    config.scene = scene_from(vm, file, where);
    validate_scene(config.scene, where);
    // Blocks are clipped to the walls: a valid-looking block can still hold no particle.
    if (initial_positions(config.scene).empty()) {
        throw ConfigError(file.string() + ": the scene's particles all fall outside the walls: nothing to simulate");
    }
    config.output_dir = vm.count("output") ? std::filesystem::path(vm["output"].as<std::string>())
                                           : std::filesystem::path("output") / config.scene.name;
    config.quiet = vm["quiet"].as<bool>();
    config.movie = vm["movie"].as<bool>();
    return config;
}

}  // namespace sph
