#include "sph/io/scene_validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sph/io/config_error.hpp"
#include "sph/io/number_format.hpp"
#include "sph/model/initial_conditions.hpp"

namespace sph {
namespace {

// Beyond this a run would need more memory than the machines it is made for hold.
constexpr std::uint64_t max_particles = 50'000'000;

}  // namespace

void validate_scene(const Scene& scene, const KeyOrigin& where) {
    const auto& p = scene.params;
    const std::string origin = where("");
    // The name makes the default output folder, output/<name>: it must stay one folder there.
    const bool control = std::any_of(scene.name.begin(), scene.name.end(), [](char c) {
        const auto byte = static_cast<unsigned char>(c);
        return byte < 0x20 || byte == 0x7f;
    });
    if (scene.name.empty() || scene.name == "." || scene.name == ".." || scene.name.find('/') != std::string::npos ||
        control) {
        throw ConfigError(where("name") + ": key 'name': the scene's name becomes a folder name: it needs some "
                                          "text without '/', control characters, and other than '.' or '..'");
    }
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
                                     {"dt-max", scene.stepping.dt_max},
                                     {"c0", scene.consistent.c0},
                                     {"alpha", scene.consistent.alpha},
                                     {"background-pressure", scene.consistent.background_pressure},
                                     {"delta", scene.consistent.delta},
                                     {"smoothing-ratio", scene.consistent.smoothing_ratio}}) {
        require(std::isfinite(value), key, value, "a finite number");
    }
    if (scene.walls == WallMode::dummy_particles && scene.model != Model::consistent) {
        throw ConfigError(where("walls") + ": walls = dummy-particles belongs to model = consistent; this scene's "
                                           "model is coursework");
    }
    const Domain& box = scene.box;
    if (!(std::isfinite(box.x0 + box.x1 + box.y0 + box.y1) && box.x0 < box.x1 && box.y0 < box.y1)) {
        throw ConfigError(where("box") + ": box needs finite X0 < X1 and Y0 < Y1 [m]");
    }
    const double shorter = std::min(box.width(), box.height()), longer = std::max(box.width(), box.height());
    std::ostringstream box_text;
    box_text << "[" << box.x0 << ", " << box.x1 << "] x [" << box.y0 << ", " << box.y1 << "]";
    // A side of more than 10^5 cells is beyond what a run here can hold; the walls need room.
    {
        std::ostringstream expected;
        expected << longer * 1e-5 << " <= h < " << shorter / 2 << " [m]: at most 1e5 cells along a side of the box "
                 << box_text.str() << ", and room between its walls";
        require(p.h >= 1e-5 * longer && p.h < 0.5 * shorter, "h", p.h, expected.str());
    }
    require(p.dt > 0, "dt", p.dt, "dt > 0");
    require(p.T >= 0, "T", p.T, "T >= 0");
    require(scene.stepping.blow_up_speed > 0, "blow-up-speed", scene.stepping.blow_up_speed, "a factor > 0, or inf");
    require(scene.stepping.blow_up_density > 1, "blow-up-density", scene.stepping.blow_up_density,
            "a factor > 1, or inf");
    require(scene.stepping.blow_up_energy > 0, "blow-up-energy", scene.stepping.blow_up_energy,
            "a fraction of the energy scale > 0, or inf");
    require(scene.stepping.dt_max >= 0, "dt-max", scene.stepping.dt_max, "dt-max > 0 [s], or 0 for dt");
    require(p.T / p.dt < 1e12, "T", p.T, "T / dt below 1e12 steps");
    require(p.e >= 0 && p.e <= 1, "e", p.e, "0 <= e <= 1");
    require(p.k >= 0, "k", p.k, "k >= 0");
    require(p.rho0 > 0, "rho0", p.rho0, "rho0 > 0");
    require(p.mu >= 0, "mu", p.mu, "mu >= 0");
    require(scene.consistent.c0 >= 0, "c0", scene.consistent.c0, "c0 > 0 [m/s], or 0 for 10 x the fall's speed");
    require(scene.consistent.alpha >= 0, "alpha", scene.consistent.alpha, "alpha >= 0");
    require(scene.consistent.background_pressure >= 0, "background-pressure", scene.consistent.background_pressure,
            "a pressure >= 0 [Pa]");
    require(scene.consistent.delta >= 0 && scene.consistent.delta <= 1, "delta", scene.consistent.delta,
            "0 <= delta <= 1 (0.1 is the usual)");
    // Below 1.2 the kernel holds too few neighbours for its sums (about 18); at 3 a step costs about
    // five times the default's (the neighbours grow with the square of the ratio).
    require(scene.consistent.smoothing_ratio >= 1.2 && scene.consistent.smoothing_ratio <= 3, "smoothing-ratio",
            scene.consistent.smoothing_ratio, "1.2 <= smoothing-ratio <= 3 (1.3 is the default)");
    if (scene.consistent.delta > 0 && scene.consistent.density == DensityMode::summation) {
        throw ConfigError(where("delta") + ": delta = " + shortest_number(scene.consistent.delta) +
                          " diffuses the continuity equation's density; density = summation has none (give delta = 0, "
                          "or density = continuity)");
    }
    require(scene.particles.spacing == 0 || scene.particles.spacing >= 1e-6, "spacing", scene.particles.spacing,
            "spacing >= 1e-6 [m], or 0 for h");
    require(scene.particles.noise >= 0 && scene.particles.noise < 0.5, "noise", scene.particles.noise,
            "0 <= noise < 0.5");
    for (const auto& [x, y] : scene.particles.points) {
        if (!box.contains(x, y)) {
            std::ostringstream message;
            message << where("point") << ": point (" << x << ", " << y << ") lies outside the box " << box_text.str();
            throw ConfigError(message.str());
        }
    }
    for (const auto& b : scene.particles.blocks) {
        if (!(std::isfinite(b.x0 + b.x1 + b.y0 + b.y1) && b.x0 <= b.x1 && b.y0 <= b.y1)) {
            throw ConfigError(origin + ": block needs finite X0 <= X1 and Y0 <= Y1");
        }
    }
    for (const auto& d : scene.particles.discs) {
        if (!(std::isfinite(d.cx + d.cy + d.r) && d.r >= 0 && d.r <= longer)) {
            std::ostringstream message;
            message << where("disc") << ": disc needs a finite radius 0 <= R <= " << longer << " [m]";
            throw ConfigError(message.str());
        }
        if (!box.contains(d.cx, d.cy)) {
            throw ConfigError(where("disc") + ": disc centre lies outside the box " + box_text.str());
        }
    }
    // Counted, not made: a scene of a billion particles is refused before any memory is taken.
    const std::uint64_t count = particle_count(scene);
    if (count > max_particles) {
        std::ostringstream message;
        message << origin << ": the scene would hold " << count << " particles (at most " << max_particles
                << "): use a larger spacing or h";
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
    // Blocks are clipped to the walls: a valid-looking block can still hold no particle.
    if (count == 0) throw ConfigError(origin + ": the scene's particles all fall outside the walls: nothing to simulate");
}

}  // namespace sph
