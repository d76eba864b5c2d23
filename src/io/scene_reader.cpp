#include "sph/io/scene_reader.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <sstream>

#include "sph/data/names.hpp"
#include "sph/io/frame_layout.hpp"

namespace sph {
namespace {

// The scene keys that hold one number, with the field each one sets.
struct NumberKey {
    const char* name;
    const char* help;  ///< the default is appended
    double& (*field)(Scene&);
};

// clang-format off
const NumberKey number_keys[] = {
    {"k", "gas constant [m^2/s^2]", [](Scene& s) -> double& { return s.params.k; }},
    {"rho0", "resting density [kg/m^3]", [](Scene& s) -> double& { return s.params.rho0; }},
    {"mu", "viscosity [Pa s]", [](Scene& s) -> double& { return s.params.mu; }},
    {"g", "gravity, towards -y [m/s^2]", [](Scene& s) -> double& { return s.params.g; }},
    {"h", "kernel radius [m]", [](Scene& s) -> double& { return s.params.h; }},
    {"e", "coefficient of restitution", [](Scene& s) -> double& { return s.params.e; }},
    {"dt", "time step [s]; in adaptive mode the output interval", [](Scene& s) -> double& { return s.params.dt; }},
    {"T", "total time [s]", [](Scene& s) -> double& { return s.params.T; }},
    {"dt-max", "adaptive mode: the largest step [s]; 0 means dt", [](Scene& s) -> double& { return s.stepping.dt_max; }},
    {"blow-up-speed", "stop when a speed exceeds this many times the reference speed: sqrt(k), at least the speed "
                      "of a fall across the box, the initial speed or 1 m/s (inf: never)",
     [](Scene& s) -> double& { return s.stepping.blow_up_speed; }},
    {"blow-up-density", "stop when a density exceeds this many times rho0 (inf: never)",
     [](Scene& s) -> double& { return s.stepping.blow_up_density; }},
    {"blow-up-energy", "stop when E_k + E_p grows above its value after step 1 plus the elastic energy then by more "
                       "than this fraction of the energy scale (inf: never)",
     [](Scene& s) -> double& { return s.stepping.blow_up_energy; }},
    {"spacing", "grid spacing of blocks and discs [m]; 0 means h", [](Scene& s) -> double& { return s.particles.spacing; }},
    {"noise", "initial noise amplitude, a fraction of the spacing", [](Scene& s) -> double& { return s.particles.noise; }},
    {"c0", "consistent model: speed of sound [m/s]; 0 means 10 x the largest speed of a fall or throw",
     [](Scene& s) -> double& { return s.consistent.c0; }},
    {"alpha", "consistent model: Monaghan's artificial viscosity; 0: none", [](Scene& s) -> double& { return s.consistent.alpha; }},
    {"background-pressure", "consistent model: pressure added to Tait's [Pa]",
     [](Scene& s) -> double& { return s.consistent.background_pressure; }},
    {"delta", "consistent model: delta-SPH density diffusion, with density = continuity; 0: none",
     [](Scene& s) -> double& { return s.consistent.delta; }},
    {"smoothing-ratio", "consistent model: smoothing length per particle spacing",
     [](Scene& s) -> double& { return s.consistent.smoothing_ratio; }},
};
// clang-format on

std::string format_default(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

template <typename Enum>
std::string default_word(Enum value) {
    return " (" + std::string(to_string(value)) + ")";
}

OptionTable make_scene_keys() {
    Scene defaults;
    OptionTable table{"Scene keys (case file or command line)", {}};
    auto& keys = table.options;
    keys.push_back({"name", OptionSpec::value, "NAME", "scene name (default: the case file's name)"});
    for (const NumberKey& key : number_keys) {
        keys.push_back({key.name, OptionSpec::value, "NUMBER",
                        std::string(key.help) + " (" + format_default(key.field(defaults)) + ")"});
    }
    keys.push_back({"model", OptionSpec::value, "MODEL",
                    word_list<Model>() + ": model.md, or weakly compressible SPH with Wendland C2, Tait and a "
                                         "symmetric pressure force" + default_word(defaults.model)});
    keys.push_back({"dt-mode", OptionSpec::value, "MODE",
                    word_list<DtMode>() + ": dt as given, or from the stability limits" +
                        default_word(defaults.stepping.mode)});
    keys.push_back({"scheme", OptionSpec::value, "SCHEME",
                    word_list<Scheme>() + " (model.md; or predicted viscous velocities and reflecting walls)" +
                        default_word(defaults.stepping.scheme)});
    keys.push_back({"box", OptionSpec::words, "X0 X1 Y0 Y1", "the box whose sides are the walls [m] (0 1 0 1)"});
    keys.push_back({"walls", OptionSpec::value, "WALLS", word_list<WallMode>() + default_word(defaults.walls)});
    keys.push_back({"wall-slip", OptionSpec::value, "SLIP",
                    "walls = dummy-particles: " + word_list<WallSlip>() + default_word(defaults.consistent.wall_slip)});
    keys.push_back({"density", OptionSpec::value, "DENSITY",
                    "consistent model: " + word_list<DensityMode>() + " (delta 0 unless given)" +
                        default_word(defaults.consistent.density)});
    keys.push_back({"terms", OptionSpec::words, "TERM...",
                    "force terms, any of: " + word_list<Term>(" ", " ") + " (all)"});
    keys.push_back({"point", OptionSpec::words, "X Y", "a particle [m]; a coordinate may be the word h (repeatable)"});
    keys.push_back({"block", OptionSpec::words, "X0 X1 Y0 Y1", "a grid block [m] (repeatable)"});
    keys.push_back({"disc", OptionSpec::words, "CX CY R", "a grid disc [m] (repeatable)"});
    keys.push_back({"seed", OptionSpec::value, "N", "seed of the initial noise, a whole number >= 0 (0)"});
    keys.push_back({"velocity", OptionSpec::words, "VX VY", "initial velocity of every particle [m/s] (0 0)"});
    keys.push_back({"outputs", OptionSpec::words, "OUTPUT...",
                    "files to write, any of: " + word_list<Output>(" ", " ") + " (all but diagnostics)"});
    keys.push_back({"frame-every", OptionSpec::value, "K", "output times between frames and .vtp files; 0: none (0)"});
    keys.push_back({"checkpoint-every", OptionSpec::value, "K",
                    "output times between checkpoints, and one at the end; 0: only when stopped (0)"});
    keys.push_back({"color-by", OptionSpec::value, "FIELD",
                    "frame colours: " + word_list<ColorField>() + default_word(defaults.visuals.color_by)});
    keys.push_back({"color-range", OptionSpec::words, "LO HI",
                    "colour range in the field's units (default: from the scene)"});
    keys.push_back({"colormap", OptionSpec::value, "MAP",
                    "frame colours: " + word_list<ColorMap>() + default_word(defaults.visuals.colormap)});
    keys.push_back({"frame-size", OptionSpec::value, "W[xH]",
                    "frame size in pixels; without H as tall as the box needs (1024 wide)"});
    keys.push_back({"refresh-energy-plot", OptionSpec::value, "BOOL", "redraw energy.png at every frame (false)"});
    keys.push_back({"plot-elastic-energy", OptionSpec::value, "BOOL",
                    "energy.png also draws the elastic energy the fluid stores, m k sum(ln(rho/rho0) + rho0/rho - 1) (false)"});
    keys.push_back({"antialias", OptionSpec::value, "BOOL",
                    "smooth the frames' edges with FXAA; 16 times a frame's time on llvmpipe (false)"});
    keys.push_back({"exclude", OptionSpec::value, "BOOL",
                    "remove the particles that leave the box and go on (listed in excluded.txt) (false)"});
    return table;
}

// Reads one word of `key`, or nothing when the key was not given.
const Token* single(const Settings& settings, const std::string& key) {
    const auto it = settings.find(key);
    return it == settings.end() ? nullptr : &it->second.front();
}

[[noreturn]] void refuse(const Token& token, const std::string& key, const std::string& expected) {
    throw ConfigError(token.origin + ": key '" + key + "': '" + token.text + "' is not " + expected);
}

// The whole word as a number, as strtod reads it ("1e-4", "inf", "nan"); nothing else may follow.
double number_of(const Token& token, const std::string& key, double h = 0.0, bool h_allowed = false) {
    if (h_allowed && token.text == "h") return h;
    const char* begin = token.text.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    if (token.text.empty() || std::isspace(static_cast<unsigned char>(token.text[0])) ||
        end != begin + token.text.size()) {
        refuse(token, key, "a number");
    }
    return value;
}

// A whole number >= 0, read by hand: a plain unsigned conversion would take "-1" as 2^64 - 1.
std::uint64_t whole_number_of(const Token& token, const std::string& key) {
    const std::string& text = token.text;
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
        refuse(token, key, "a whole number >= 0");
    }
    errno = 0;
    const auto value = std::strtoull(text.c_str(), nullptr, 10);
    if (errno == ERANGE) refuse(token, key, "a whole number below 2^64");
    return value;
}

template <typename Enum>
void read_word(const Settings& settings, const std::string& key, Enum& target) {
    const Token* token = single(settings, key);
    if (token == nullptr) return;
    const auto value = from_word<Enum>(token->text);
    if (!value) refuse(*token, key, "one of " + word_list<Enum>());
    target = *value;
}

template <typename Enum>
void read_set(const Settings& settings, const std::string& key, EnumSet<Enum>& target) {
    const auto it = settings.find(key);
    if (it == settings.end()) return;
    target = {};
    for (const Token& token : it->second) {
        const auto value = from_word<Enum>(token.text);
        if (!value) refuse(token, key, "one of " + word_list<Enum>());
        target.add(*value);
    }
}

// The words of `key` as groups of `arity` numbers.
std::vector<std::vector<double>> tuples_of(const Settings& settings, const std::string& key, std::size_t arity,
                                           double h) {
    const auto it = settings.find(key);
    if (it == settings.end()) return {};
    const auto& tokens = it->second;
    if (tokens.size() % arity != 0) {
        throw ConfigError(tokens.back().origin + ": key '" + key + "': expected groups of " + std::to_string(arity) +
                          " numbers, got " + std::to_string(tokens.size()));
    }
    std::vector<std::vector<double>> tuples;
    for (std::size_t i = 0; i < tokens.size(); i += arity) {
        std::vector<double> tuple;
        for (std::size_t j = 0; j < arity; ++j) tuple.push_back(number_of(tokens[i + j], key, h, key == "point" || key == "block" || key == "disc"));
        tuples.push_back(tuple);
    }
    return tuples;
}

// One group of `arity` numbers, for keys that take a single pair.
std::vector<double> one_tuple_of(const Settings& settings, const std::string& key, std::size_t arity, double h) {
    const auto tuples = tuples_of(settings, key, arity, h);
    if (tuples.size() > 1) {
        throw ConfigError(settings.at(key).back().origin + ": key '" + key + "': expected one group of " +
                          std::to_string(arity) + " numbers");
    }
    return tuples.empty() ? std::vector<double>{} : tuples.front();
}

// true or false (yes/no, on/off, 1/0).
void read_flag(const Settings& settings, const std::string& key, bool& flag) {
    if (const Token* token = single(settings, key)) {
        const std::string& word = token->text;
        if (word == "true" || word == "yes" || word == "on" || word == "1") {
            flag = true;
        } else if (word == "false" || word == "no" || word == "off" || word == "0") {
            flag = false;
        } else {
            refuse(*token, key, "true or false");
        }
    }
}

// A count of output times: a whole number, at most 2^62.
void read_interval(const Settings& settings, const std::string& key, long& interval) {
    if (const Token* token = single(settings, key)) {
        const auto every = whole_number_of(*token, key);
        if (every > static_cast<std::uint64_t>(1) << 62) refuse(*token, key, "a number of output times");
        interval = static_cast<long>(every);
    }
}

void read_visuals(const Settings& settings, Visuals& visuals) {
    read_interval(settings, "frame-every", visuals.frame_every);
    read_word(settings, "color-by", visuals.color_by);
    if (const auto range = one_tuple_of(settings, "color-range", 2, 0.0); !range.empty()) {
        visuals.color_range = {range[0], range[1]};
    }
    read_word(settings, "colormap", visuals.colormap);
    visuals.height = 0;  // fitted to the box below, unless given
    if (const Token* token = single(settings, "frame-size")) {
        int width = 0, height = 0;
        char separator = 0, extra = 0;
        std::istringstream in(token->text);
        const bool width_only = (in >> width) && in.eof();
        if (!width_only && (!(in >> separator >> height) || separator != 'x' || (in >> extra))) {
            refuse(*token, "frame-size", "WIDTH or WIDTHxHEIGHT (like 1024 or 1024x768)");
        }
        visuals.width = width;
        visuals.height = height;
    }
    read_flag(settings, "refresh-energy-plot", visuals.refresh_energy_plot);
    read_flag(settings, "antialias", visuals.antialias);
    read_flag(settings, "plot-elastic-energy", visuals.plot_elastic_energy);
}

}  // namespace

const OptionTable& scene_keys() {
    static const OptionTable table = make_scene_keys();
    return table;
}

std::string origin_of(const Settings& settings, const std::string& key, const std::filesystem::path& file) {
    const Token* token = key.empty() ? nullptr : single(settings, key);
    return token != nullptr ? token->origin : file.string();
}

Scene read_scene(const Settings& settings, const std::filesystem::path& file) {
    Scene scene;
    scene.source_file = file.string();
    const Token* name = single(settings, "name");
    scene.name = name != nullptr ? name->text : file.stem().string();
    for (const NumberKey& key : number_keys) {
        if (const Token* token = single(settings, key.name)) key.field(scene) = number_of(*token, key.name);
    }
    read_word(settings, "model", scene.model);
    if (scene.model == Model::coursework) {
        for (const char* key : {"c0", "alpha", "background-pressure", "wall-slip", "density", "delta", "smoothing-ratio"}) {
            if (const Token* token = single(settings, key)) {
                throw ConfigError(token->origin + ": key '" + key + "' belongs to model = consistent; this scene's "
                                  "model is coursework (give model = consistent, or drop the key)");
            }
        }
    }
    read_word(settings, "walls", scene.walls);
    read_word(settings, "wall-slip", scene.consistent.wall_slip);
    read_word(settings, "density", scene.consistent.density);
    // The diffusion acts on the continuity equation's density: summation has nothing for it to smooth.
    if (scene.consistent.density == DensityMode::summation && single(settings, "delta") == nullptr) {
        scene.consistent.delta = 0.0;
    }
    read_word(settings, "dt-mode", scene.stepping.mode);
    read_word(settings, "scheme", scene.stepping.scheme);
    read_set(settings, "terms", scene.terms);
    read_set(settings, "outputs", scene.outputs);
    read_visuals(settings, scene.visuals);
    read_interval(settings, "checkpoint-every", scene.checkpoint_every);
    read_flag(settings, "exclude", scene.exclude);

    if (const auto box = one_tuple_of(settings, "box", 4, 0.0); !box.empty()) scene.box = {box[0], box[1], box[2], box[3]};
    // Validation refuses a bad width or box later, with the key's name.
    if (scene.visuals.height == 0 && scene.box.width() > 0 && scene.box.height() > 0 && scene.visuals.width >= 16) {
        scene.visuals.height = fitted_frame_height(scene.visuals.width, scene.box);
    }
    const double h = scene.params.h;
    ParticleSources& particles = scene.particles;
    if (const Token* token = single(settings, "seed")) particles.seed = whole_number_of(*token, "seed");
    for (const auto& t : tuples_of(settings, "point", 2, h)) particles.points.push_back({t[0], t[1]});
    for (const auto& t : tuples_of(settings, "block", 4, h)) particles.blocks.push_back({t[0], t[1], t[2], t[3]});
    for (const auto& t : tuples_of(settings, "disc", 3, h)) particles.discs.push_back({t[0], t[1], t[2]});
    if (const auto velocity = one_tuple_of(settings, "velocity", 2, h); !velocity.empty()) {
        particles.velocity = {velocity[0], velocity[1]};
    }
    return scene;
}

}  // namespace sph
