// The stability map: which time steps keep a scene stable as the stiffness k and the viscosity mu
// grow, against the limits of time_step.hpp with their coefficients. Its tables are where those
// coefficients and the blow-up thresholds come from (docs/stability.md).

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sph/render/chart.hpp"
#include "sph/model/time_step.hpp"
#include "sph/study/study.hpp"

namespace sph::study {
namespace {

namespace fs = std::filesystem;

// "acoustic 2.5, viscous 0.15, force 0.25".
std::string coefficients_in_use() {
    std::string text;
    for (int which = 0; which < limit_count; ++which) {
        text += std::string(which > 0 ? ", " : "") + limit_names[which] + " " + number(stability_coefficients.of(which));
    }
    return text;
}

struct MapRun {
    double parameter;  ///< k or mu
    double dt;
    RunResult result;
    double reference_speed;  ///< of the run's own scene [m/s]
};

struct Sweep {
    std::string name;       ///< file stem
    std::string parameter;  ///< "k" or "mu"
    std::string unit;
    std::string title;
    std::vector<std::string> fixed;  ///< further overrides of the scene
    std::vector<double> values;
    std::function<std::vector<double>(double)> steps;  ///< the dt values tried at a parameter value
};


std::vector<MapRun> run_sweep(const Sweep& sweep, const std::string& case_name, double T) {
    std::vector<MapRun> runs;
    for (const double value : sweep.values) {
        for (const double dt : sweep.steps(value)) {
            // T is rounded up to a whole number of steps.
            const double whole_T = std::ceil(T / dt - 1e-9) * dt;
            std::vector<std::string> overrides = {"--" + sweep.parameter, number(value, 17), "--dt", number(dt, 17),
                                                  "--T", number(whole_T, 17), "--blow-up-speed", "inf",
                                                  "--blow-up-density", "inf"};
            overrides.insert(overrides.end(), sweep.fixed.begin(), sweep.fixed.end());
            const Scene scene = load_scene(case_name, overrides);
            MapRun run{value, dt, run_scene(scene), reference_speed(scene)};
            std::fprintf(stderr, "  %s = %-8g dt = %-10.4g %s (%.2f s)\n", sweep.parameter.c_str(), value, dt,
                         run.result.stable ? "stable" : "unstable", run.result.wall_seconds);
            runs.push_back(std::move(run));
        }
    }
    return runs;
}

// The bound the limits predict at a parameter value, with the largest speed the stable runs saw.
double predicted_bound(const Scene& scene, const Sweep& sweep, double value, const std::vector<MapRun>& runs) {
    double speed = 0.0;
    for (const MapRun& run : runs) {
        if (run.parameter == value && run.result.stable) speed = std::max(speed, run.result.proxies.max_speed);
    }
    ModelParams params = scene.params;
    (sweep.parameter == "k" ? params.k : params.mu) = value;
    return stable_step(step_limits(params, scene.terms, speed, 0.0));
}

void draw_map(const Scene& scene, const Sweep& sweep, const std::vector<MapRun>& runs, const fs::path& file) {
    render::Chart chart;
    chart.title = sweep.title;
    chart.x_title = sweep.parameter + " [" + sweep.unit + "]";
    chart.y_title = "dt [s]";
    chart.log_x = chart.log_y = true;
    render::Series stable{"stable", {}, {}, {30, 150, 60}, render::Series::points, render::Series::circle, 3.0f};
    render::Series unstable{"unstable", {}, {}, {210, 40, 40}, render::Series::points, render::Series::cross, 3.0f};
    render::Series bound{"predicted bound", {}, {}, {20, 20, 20}, render::Series::line, render::Series::circle, 2.0f};
    for (const MapRun& run : runs) {
        auto& series = run.result.stable ? stable : unstable;
        series.x.push_back(run.parameter);
        series.y.push_back(run.dt);
    }
    for (const double value : sweep.values) {
        bound.x.push_back(value);
        bound.y.push_back(predicted_bound(scene, sweep, value, runs));
    }
    chart.series = {stable, unstable, bound};
    render::draw_chart(chart, file);
}

std::string summary_table(const Scene& scene, const Sweep& sweep, const std::vector<MapRun>& runs) {
    std::vector<Row> rows;
    for (const double value : sweep.values) {
        const MapRun* largest_stable = nullptr;
        const MapRun* smallest_unstable = nullptr;
        for (const MapRun& run : runs) {
            if (run.parameter != value) continue;
            if (run.result.stable && (!largest_stable || run.dt > largest_stable->dt)) largest_stable = &run;
            if (!run.result.stable && (!smallest_unstable || run.dt < smallest_unstable->dt)) smallest_unstable = &run;
        }
        const auto numbers = [](const MapRun* run) {
            if (!run) return std::string("-");
            return number(run->result.record.largest_number(0), 3) + " / " +
                   number(run->result.record.largest_number(1), 3);
        };
        rows.push_back({number(value, 3), largest_stable ? number(largest_stable->dt, 3) : "-", numbers(largest_stable),
                        smallest_unstable ? number(smallest_unstable->dt, 3) : "-", numbers(smallest_unstable),
                        number(predicted_bound(scene, sweep, value, runs), 3)});
    }
    return markdown_table({sweep.parameter, "largest stable dt [s]", "its acoustic / viscous number",
                           "smallest unstable dt [s]", "its acoustic / viscous number", "predicted bound [s]"},
                          rows);
}

std::vector<Row> csv_rows(const std::vector<MapRun>& runs, const Scene& scene) {
    std::vector<Row> rows;
    for (const MapRun& run : runs) {
        const RunResult& r = run.result;
        ModelParams params = scene.params;
        rows.push_back({number(run.parameter, 6), number(run.dt, 6), r.stable ? "stable" : "unstable",
                        std::to_string(r.steps), number(r.record.largest_number(0), 4),
                        number(r.record.largest_number(1), 4), number(r.record.largest_number(2), 4),
                        number(r.proxies.max_speed, 4), number(r.proxies.max_density / params.rho0, 4),
                        number(r.max_energy_growth, 3), r.failure});
    }
    return rows;
}

}  // namespace

int stability_map(const std::string& case_name, double T, const fs::path& docs) {
    const Scene base = load_scene(case_name, {});
    const double h = base.params.h;
    const std::vector<double> acoustic_numbers = {0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 11.0, 16.0};
    const std::vector<double> absolute_steps = {5e-5, 7e-5, 1e-4, 1.4e-4, 2e-4, 2.8e-4, 4e-4, 5.6e-4, 8e-4, 1.1e-3, 1.6e-3, 2.2e-3};
    std::vector<Sweep> sweeps;
    sweeps.push_back({"stability_k", "k", "m^2/s^2", case_name + ": dt against k (mu = " + number(base.params.mu) + ")",
                      {}, {2e3, 6.32e3, 2e4, 6.32e4, 2e5, 6.32e5, 2e6}, [&](double k) {
                          std::vector<double> steps;
                          for (const double nu : acoustic_numbers) steps.push_back(nu * h / std::sqrt(k));
                          return steps;
                      }});
    sweeps.push_back({"stability_mu", "mu", "Pa s", case_name + ": dt against mu (k = " + number(base.params.k) + ")",
                      {}, {1, 2, 5, 10, 20, 50, 100}, [&](double) { return absolute_steps; }});
    // At k = 2000 the acoustic bound stays below the viscous one up to mu = 100; a soft fluid
    // (k = 20) lets the viscous limit bind, so that its coefficient can be read off.
    sweeps.push_back({"stability_mu_soft", "mu", "Pa s", case_name + ": dt against mu (soft fluid, k = 20)",
                      {"--k", "20"}, {1, 2, 5, 10, 20, 50, 100}, [&](double) { return absolute_steps; }});

    // Files and the page's section are named after the scene, so that maps of several scenes sit
    // side by side.
    const std::string stem = fs::path(case_name).filename().string();
    for (Sweep& sweep : sweeps) sweep.name = stem + "_" + sweep.name.substr(sweep.name.find('_') + 1);
    fs::create_directories(docs / "stability");
    std::string page;
    page += machine_note() + " Scene `" + case_name + "`, T = " + number(T) +
            " s per run, speed and density thresholds off; unstable: non-finite values or E_k + E_p grown beyond "
            "its value after the first step plus the elastic energy then stored by more than " +
            number(100 * energy_growth_tolerance) + " % of the energy scale. The predicted bound is the acoustic and "
            "viscous one (the force bound depends on each run's accelerations). Coefficients in use: " +
            coefficients_in_use() + ".\n\n";
    double stable_speed = 0, stable_density = 0, stable_growth = 0, unstable_speed = no_limit,
           unstable_density = no_limit;
    for (const Sweep& sweep : sweeps) {
        std::fprintf(stderr, "%s\n", sweep.title.c_str());
        Scene scene = base;
        if (!sweep.fixed.empty()) scene = load_scene(case_name, sweep.fixed);
        const auto runs = run_sweep(sweep, case_name, T);
        write_csv(docs / "stability" / (sweep.name + ".csv"),
                  {sweep.parameter, "dt", "outcome", "steps", "acoustic_number", "viscous_number", "force_number",
                   "max_speed", "max_density_over_rho0", "max_energy_growth", "failure"},
                  csv_rows(runs, scene));
        draw_map(scene, sweep, runs, docs / "stability" / (sweep.name + ".png"));
        page += "### " + sweep.title + "\n\n" + summary_table(scene, sweep, runs) + "\n![" + sweep.title +
                "](stability/" + sweep.name + ".png)\n\n";
        for (const MapRun& run : runs) {
            const double speed = run.result.proxies.max_speed / run.reference_speed;
            const double density = run.result.proxies.max_density / scene.params.rho0;
            if (run.result.stable) {
                stable_speed = std::max(stable_speed, speed);
                stable_density = std::max(stable_density, density);
                stable_growth = std::max(stable_growth, run.result.max_energy_growth);
            } else {
                unstable_speed = std::min(unstable_speed, speed);
                unstable_density = std::min(unstable_density, density);
            }
        }
    }
    page += "Blow-up indicators over all sweeps: stable runs grew by at most " + number(100 * stable_growth, 3) +
            " % of the energy scale (the test stops at " + number(100 * energy_growth_tolerance) +
            " %), and reached at most speed / reference speed " + number(stable_speed, 3) + " and density / rho0 " +
            number(stable_density, 3) +
            "; unstable runs, when stopped, had at least " + number(unstable_speed, 3) + " and " +
            number(unstable_density, 3) + ". Thresholds in use: speed " + number(Stepping{}.blow_up_speed) +
            ", density " + number(Stepping{}.blow_up_density) + ".\n";
    replace_generated(docs / "stability.md", "stability map of " + stem, page);
    std::fprintf(stderr, "wrote %s\n", (docs / "stability.md").c_str());
    return 0;
}

}  // namespace sph::study
