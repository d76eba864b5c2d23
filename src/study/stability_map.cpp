// The stability map: the time steps at which a scene stays stable as its stiffness, its viscosity
// and h change, for either model. A run counts as unstable when its values go non-finite or when
// at T its particles have departed from a reference run's (the same scene at a sixteenth of the
// grid's unit) by three times what the line's smallest dt departs, RMS (departure_limit), or when
// its speeds have outrun the reference's tenfold (speed_departure_limit): a criterion that owes nothing to the limits,
// coefficients and blow-up thresholds the map is there to set, which are all off in its runs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sph/data/names.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/study/stability_parts.hpp"
#include "sph/study/study.hpp"

namespace sph::study {
namespace {

namespace fs = std::filesystem;

// One sweep: a scene key over its values, with further keys fixed.
struct Sweep {
    std::string line;  ///< its name in the files
    std::string key;
    std::vector<double> values;  ///< c0: factors of the scene's own sound speed
    std::vector<std::string> fixed;
    bool at_large_h = false;  ///< also run on the case scaled up to h = 0.5
};

std::vector<Sweep> sweeps_of(Model model) {
    if (model == Model::coursework) {
        return {{"k", "k", {2e3, 2e4, 2e5, 2e6}, {}, true},
                {"mu", "mu", {10, 100}, {}, false},
                // A soft fluid lets the viscous limit bind, so that its coefficient can be read off.
                {"mu-soft", "mu", {1, 10, 100}, {"--k", "20"}, false}};
    }
    return {{"c0", "c0", {0.5, 1, 2}, {}, true},
            // The viscous limit binds in water only beyond about mu = 300 Pa s at this sound speed.
            {"mu", "mu", {300, 1000}, {}, false}};
}

// The case grown by `factor` in every length (box, particles, h) and sqrt(factor) in every speed
// and time: in the coursework model a similar flow (pressure and gravity accelerations both stay
// as they are), so that a large h is tried on a scene with as many particles as the case has.
Scene scaled(Scene scene, double factor) {
    if (factor == 1.0) return scene;
    const double speed = std::sqrt(factor);
    scene.box = {scene.box.x0 * factor, scene.box.x1 * factor, scene.box.y0 * factor, scene.box.y1 * factor};
    for (auto& point : scene.particles.points) point = {point[0] * factor, point[1] * factor};
    for (auto& b : scene.particles.blocks) b = {b.x0 * factor, b.x1 * factor, b.y0 * factor, b.y1 * factor};
    for (auto& d : scene.particles.discs) d = {d.cx * factor, d.cy * factor, d.r * factor};
    scene.particles.spacing *= factor;
    scene.particles.velocity = {scene.particles.velocity[0] * speed, scene.particles.velocity[1] * speed};
    scene.params.h *= factor;
    scene.consistent.c0 *= speed;
    return scene;
}

// The scene run to T on the step nearest below dt that divides T, so that every run of a line
// ends at the same time.
Scene stepped_to(Scene scene, double dt, double T) {
    scene.params.dt = T / std::ceil(T / dt - 1e-9);
    scene.params.T = T;
    return scene;
}

MapRun record_of(const Scene& scene, const RunResult& result, const RunResult& reference, const MapRun& where) {
    MapRun run = where;
    run.dt = scene.params.dt;
    for (int which = 0; which < limit_count; ++which) {
        const double smallest = reference.record.limit_range(which).min;
        run.numbers[which] = smallest < no_limit ? run.dt / smallest : 0.0;
    }
    run.speed_ratio = result.proxies.max_speed / reference_speed(scene);
    run.density_ratio = result.proxies.max_density / scene.params.rho0;
    run.energy_growth = result.max_energy_growth;
    run.steps = result.steps;
    return run;
}

// The runs of one value of a sweep: the reference, then dt up the grid (a quarter octave apart,
// from an eighth of the smaller of the acoustic and viscous limits at rest) to the first unstable.
void run_line(const Scene& scene, double T, MapRun where, std::vector<MapRun>& runs) {
    const StepLimits at_rest = step_limits(scene, 0.0, 0.0);
    const bool viscous = at_rest.viscous < at_rest.acoustic;
    const double unit = viscous ? at_rest.viscous : at_rest.acoustic;
    where.grid_limit = limit_names[viscous ? 1 : 0];
    const double spacing = particle_spacing(scene);
    const Scene reference_scene = stepped_to(scene, unit / 16, T);
    const RunResult reference = run_scene(reference_scene);
    if (!reference.stable) {
        throw std::runtime_error(where.scene + " at h = " + number(where.h) + ", " + where.key + " = " +
                                 number(where.value) + ": the reference run failed: " + reference.failure);
    }
    where.outcome = "reference";
    runs.push_back(record_of(reference_scene, reference, reference, where));
    double threshold = 0.0;
    // Up to 32 units, and at least 50 steps to T.
    for (int quarter = -12; quarter <= 20 && unit * std::exp2(quarter / 4.0) <= T / 50; ++quarter) {
        const double dt = unit * std::exp2(quarter / 4.0);
        const Scene stepped = stepped_to(scene, dt, T);
        const RunResult result = run_scene(stepped);
        MapRun run = record_of(stepped, result, reference, where);
        run.departure = result.stable ? rms_distance(result.final_state, reference.final_state) / spacing : NAN;
        if (threshold == 0.0) threshold = departure_limit * std::max(1.0, result.stable ? run.departure : 0.0);
        run.departure_threshold = threshold;
        const bool departed = result.stable && !(run.departure <= threshold);
        const bool outran = result.stable && result.proxies.max_speed > speed_departure_limit * reference.proxies.max_speed;
        run.outcome = result.stable && !departed && !outran ? "stable" : "unstable";
        run.reason = !result.stable ? "non-finite" : departed ? "departed" : outran ? "outran" : "";
        std::fprintf(stderr, "  h = %-7g %s = %-8g dt = %-10.4g %s %s (departure %.3g, %.2f s)\n", where.h,
                     where.key.c_str(), where.value, run.dt, run.outcome.c_str(), run.reason.c_str(), run.departure,
                     result.wall_seconds);
        runs.push_back(run);
        if (run.outcome == "unstable") break;
    }
}

}  // namespace

int stability_map(const std::string& case_name, const std::string& model_name, double T, const fs::path& docs) {
    const Model model = from_word<Model>(model_name).value_or(Model::coursework);
    std::vector<std::string> base = {"--blow-up-speed", "inf", "--blow-up-density", "inf", "--blow-up-energy", "inf"};
    if (model == Model::consistent) base.insert(base.end(), {"--model", "consistent", "--walls", "dummy-particles"});
    const Scene as_written = load_scene(case_name, base);
    const double case_h = as_written.params.h;
    const std::string stem = fs::path(case_name).filename().string();
    // Three h a factor of 4 apart on the case as written, and the case grown to h = 0.5.
    struct Resolution {
        double h, geometry;
    };
    const std::vector<Resolution> resolutions = {{case_h / 2, 1}, {case_h, 1}, {2 * case_h, 1}, {0.5, 0.5 / case_h}};
    std::vector<MapRun> runs;
    for (const Sweep& sweep : sweeps_of(model)) {
        for (const Resolution& resolution : resolutions) {
            if (resolution.geometry != 1 && !sweep.at_large_h) continue;
            std::vector<std::string> overrides = base;
            overrides.insert(overrides.end(), sweep.fixed.begin(), sweep.fixed.end());
            if (resolution.geometry == 1) overrides.insert(overrides.end(), {"--h", number(resolution.h, 17)});
            const Scene line_scene = scaled(load_scene(case_name, overrides), resolution.geometry);
            const double line_T = T * std::sqrt(resolution.geometry);
            for (const double value : sweep.values) {
                Scene scene = line_scene;
                MapRun where;
                where.scene = stem;
                where.model = model_name;
                where.h = resolution.h;
                where.geometry = resolution.geometry;
                where.line = sweep.line;
                where.key = sweep.key;
                where.value = value;
                if (sweep.key == "k") scene.params.k = value;
                if (sweep.key == "mu") scene.params.mu = value;
                if (sweep.key == "c0") scene.consistent.c0 = where.value = value * resolved_sound_speed(line_scene);
                std::fprintf(stderr, "%s %s: %s = %g at h = %g\n", stem.c_str(), model_name.c_str(), sweep.key.c_str(),
                             where.value, resolution.h);
                run_line(scene, line_T, where, runs);
            }
        }
    }
    fs::create_directories(docs / "stability");
    const fs::path csv = docs / "stability" / (stem + "_" + model_name + ".csv");
    write_map_csv(csv, runs);
    std::fprintf(stderr, "wrote %s\n", csv.c_str());
    write_stability_pages(docs);
    return 0;
}

}  // namespace sph::study
