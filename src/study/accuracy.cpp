// Error against run time: how close each scheme and time-step mode gets to a converged answer or
// to measurements, and what that costs. Writes docs/accuracy/ (CSV, plots) and the generated part
// of docs/accuracy.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "sph/render/chart.hpp"
#include "sph/study/accuracy_findings.hpp"
#include "sph/study/accuracy_parts.hpp"
#include "sph/study/study.hpp"

namespace sph::study {
namespace {

namespace fs = std::filesystem;

// Time convergence: RMS position error at T against a run with the smallest dt / 64.
void time_convergence(const std::string& scene_name, double T, const std::vector<double>& steps,
                      std::vector<Point>& points) {
    const std::string study = "time: " + scene_name;
    for (const char* scheme : scheme_names) {
        const std::vector<std::string> common = {"--T", number(T, 17), "--scheme", scheme};
        const double reference_dt = steps.back() / 64;
        const RunResult reference = run_scene(load_scene(scene_name, with(common, {"--dt", number(reference_dt, 17)})));
        if (!reference.stable) throw std::runtime_error(study + ": the reference run failed: " + reference.failure);
        for (const char* mode : {"fixed", "adaptive"}) {
            for (const double dt : steps) {
                Point p{study, scene_name, scheme, mode, dt, {}, NAN};
                p.result = run_scene(load_scene(scene_name, with(common, {"--dt", number(dt, 17), "--dt-mode", mode})));
                if (p.result.stable) p.error = rms_distance(p.result.final_state, reference.final_state);
                log_point(p);
                points.push_back(std::move(p));
            }
        }
    }
}

// A resting layer of depth 0.2 m, sampled at 1, 3 and 10 s: the pressure averaged over each layer
// of particles against rho0 g (H - y), RMS over the layers relative to rho0 g H, where H is the top
// of the top layer's share (max y + s / 2). Also the interior pressure gradient (a least-squares
// line through the layers) over -rho0 g: 1 for a hydrostatic profile; and how far E_p still swings
// after the first second. At the coursework's spacing s = h for three h, and at s = h / 2 and
// h / 3 (more neighbours in the kernel).
void resting_tank(const std::vector<TankCase>& cases, AccuracyFindings& findings, std::vector<Row>& rows) {
    constexpr auto times = TankFindings::times;
    for (const TankCase& layout : cases) {
        const auto [h, spacing] = layout;
        const std::string label = "tank, h/s = " + number(h / spacing, 2);
        const Scene scene = load_scene("dam-break", {"--block", "0 1 0 0.2", "--h", number(h, 17), "--spacing",
                                                     number(spacing, 17), "--noise", "0", "--dt", "0.01", "--T",
                                                     number(times.back(), 17), "--dt-mode", "adaptive"});
        TankFindings tank{layout};
        tank.error.fill(NAN);
        tank.gradient.fill(NAN);
        double lowest = INFINITY, highest = -INFINITY, potential_sum = 0, samples = 0;
        const auto sample = [&](const Simulation& s) {
            if (s.time() < times.front() - 1e-9) return;
            const double potential = s.energies().potential;
            lowest = std::min(lowest, potential), highest = std::max(highest, potential);
            potential_sum += potential, samples += 1;
            for (std::size_t k = 0; k < times.size(); ++k) {
                if (std::abs(s.time() - times[k]) > 1e-9) continue;
                const auto [error, gradient] = tank_profile(s.gather(), spacing, scene.params.rho0, scene.params.g);
                tank.error[k] = error, tank.gradient[k] = gradient;
            }
        };
        Point p{"resolution: resting tank", label, "coursework", "adaptive", h, {}, NAN};
        p.result = run_scene(scene, sample);
        tank.stable = p.result.stable;
        tank.particles = p.result.final_state.size();
        if (tank.stable) {
            p.error = tank.error.back();
            tank.potential_swing = (highest - lowest) / (2 * potential_sum / samples);
        }
        Row row = {label, number(h, 3), number(spacing, 3), std::to_string(tank.particles), number(p.error, 3)};
        for (const double gradient : tank.gradient) row.push_back(number(gradient, 3));
        row.push_back(tank.stable ? number(100 * tank.potential_swing, 2) + " %" : "-");
        end_row(std::move(row), p, rows);
        findings.tanks.push_back(tank);
        findings.points.push_back(std::move(p));
    }
}

void draw_error_against_time(const std::vector<Point>& points, const std::string& prefix, const std::string& title,
                             const std::string& error_title, const fs::path& file) {
    render::Chart chart;
    // Wide enough for the legend's longest names beside a plot of the usual size.
    chart.width = 1440;
    chart.height = 810;
    chart.title = title;
    chart.x_title = "wall time [s]";
    chart.y_title = error_title;
    chart.log_x = chart.log_y = true;
    std::map<std::string, render::Series> series;
    std::vector<std::string> order;
    for (const Point& p : points) {
        if (p.study.rfind(prefix, 0) != 0 || !std::isfinite(p.error) || p.error <= 0) continue;
        const std::string name = p.scene + ", " + p.scheme + ", " + p.mode;
        if (!series.count(name)) {
            order.push_back(name);
            series[name] = {name, {}, {}, colour_of(order.size() - 1), render::Series::line_and_points,
                            p.mode == "fixed" ? render::Series::circle : render::Series::square, 2.0f};
        }
        series[name].x.push_back(std::max(p.result.wall_seconds, 1e-4));
        series[name].y.push_back(p.error);
    }
    for (const auto& name : order) {
        auto& s = series[name];
        // Lines join the points in order of cost.
        std::vector<std::size_t> by_cost(s.x.size());
        for (std::size_t i = 0; i < by_cost.size(); ++i) by_cost[i] = i;
        std::sort(by_cost.begin(), by_cost.end(), [&](auto a, auto b) { return s.x[a] < s.x[b]; });
        render::Series sorted = s;
        for (std::size_t i = 0; i < by_cost.size(); ++i) {
            sorted.x[i] = s.x[by_cost[i]];
            sorted.y[i] = s.y[by_cost[i]];
        }
        chart.series.push_back(sorted);
    }
    render::draw_chart(chart, file);
}

// Observed orders of the time studies, over the completed fixed-mode runs with dt <= 2.5e-4: the
// least-squares slope, and the order between each two successive steps.
std::vector<OrderFindings> observed_orders(const std::vector<Point>& points) {
    std::vector<OrderFindings> orders;
    std::map<std::string, std::vector<const Point*>> runs;
    for (const Point& p : points) {
        if (p.study.rfind("time", 0) != 0 || p.mode != "fixed" || !std::isfinite(p.error) || p.resolution > 2.5e-4)
            continue;
        const std::string key = p.scene + " | " + p.scheme;
        if (!runs.count(key)) orders.push_back({p.scene, p.scheme, 0.0, {}, 0});
        runs[key].push_back(&p);
    }
    for (OrderFindings& order : orders) {
        auto& study = runs[order.scene + " | " + order.scheme];
        std::sort(study.begin(), study.end(), [](const Point* a, const Point* b) { return a->resolution > b->resolution; });
        std::vector<double> steps, errors;
        for (const Point* p : study) steps.push_back(p->resolution), errors.push_back(p->error);
        order.fitted = observed_order(steps, errors);
        for (std::size_t k = 0; k + 1 < steps.size(); ++k)
            order.pairwise.push_back(std::log(errors[k] / errors[k + 1]) / std::log(steps[k] / steps[k + 1]));
        order.runs = steps.size();
    }
    return orders;
}

std::vector<Row> order_rows(const std::vector<OrderFindings>& orders) {
    std::vector<Row> rows;
    for (const OrderFindings& order : orders) {
        std::string pairwise;
        for (const double o : order.pairwise) pairwise += (pairwise.empty() ? "" : ", ") + number(o, 2);
        rows.push_back({order.scene, order.scheme, number(order.fitted, 3), pairwise, std::to_string(order.runs)});
    }
    return rows;
}

}  // namespace

render::Colour colour_of(std::size_t index) {
    static const render::Colour palette[] = {{31, 119, 180}, {214, 39, 40},  {44, 160, 44},  {148, 103, 189},
                                             {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {127, 127, 127}};
    return palette[index % 8];
}

int accuracy_study(const fs::path& docs, const fs::path& data_dir) {
    AccuracyFindings findings;
    std::vector<Point>& points = findings.points;
    const std::vector<double> steps = {1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5, 1.5625e-5};
    std::fprintf(stderr, "time convergence\n");
    time_convergence("four-particles", 0.4, steps, points);
    time_convergence("dam-break", 0.1, steps, points);
    std::fprintf(stderr, "resolution convergence\n");
    const Measurements fronts = read_measurements(data_dir / "martin_moyce_1952_surge_front.csv");
    surge_front(fronts, read_measurements(data_dir / "martin_moyce_1952_column_height.csv"),
                {0.02, 0.01, 0.005, 0.0025}, findings);
    std::vector<Row> tank_rows;
    resting_tank({{0.02, 0.02}, {0.01, 0.01}, {0.005, 0.005}, {0.02, 0.01}, {0.02, 0.02 / 3}}, findings, tank_rows);
    std::vector<Row> consistent_tank_rows;
    for (const double ratio : {1.3, 2.0}) consistent_tank({0.02, 0.01, 0.005}, ratio, findings, consistent_tank_rows);
    std::vector<Row> consistent_energy_rows;
    consistent_energy({2e-4, 1e-4, 5e-5, 2.5e-5, 1.25e-5}, findings, consistent_energy_rows);
    findings.free_fall = {free_fall_deviation(scheme_names[0]), free_fall_deviation(scheme_names[1])};  // T = 0.3 s
    findings.orders = observed_orders(points);

    fs::create_directories(docs / "accuracy");
    std::vector<Row> rows;
    for (const Point& p : points) {
        rows.push_back({p.study, p.scene, p.scheme, p.mode, number(p.resolution, 4), std::to_string(p.result.steps),
                        number(p.result.wall_seconds, 3), std::isfinite(p.error) ? number(p.error, 3) : "-",
                        number(p.result.record.largest_number(0), 3), number(p.result.proxies.max_density_deviation, 3),
                        p.result.stable ? "completed" : "unstable"});
    }
    const Row header = {"study", "scene", "scheme", "dt mode", "dt or h", "steps", "wall [s]", "error", "max acoustic number",
                        "max density deviation", "outcome"};
    write_csv(docs / "accuracy" / "accuracy.csv", header, rows);
    draw_error_against_time(points, "time", "time convergence: RMS position error against cost", "RMS position error [m]",
                            docs / "accuracy" / "time_convergence.png");
    draw_error_against_time(points, "resolution: surge", "surge front against Martin & Moyce (1952)",
                            "RMS error of x_front / a", docs / "accuracy" / "surge_front.png");
    draw_error_against_time(points, "resolution: column", "column height against Martin & Moyce (1952)",
                            "RMS error of H / 2a", docs / "accuracy" / "column_height.png");
    draw_front_curves(findings.fronts, fronts, docs / "accuracy" / "surge_front_curves.png");

    std::string page = accuracy_reading(findings) + "\n" + machine_note() + "\n\n";
    page += "Free fall of one particle to t = 0.3 s (before its bounce), largest |y - (y0 - g dt^2 n^2 / 2)|: coursework " +
            number(findings.free_fall[0], 3) + " m, second-order " + number(findings.free_fall[1], 3) + " m.\n\n";
    page += "Observed orders (fixed dt, runs with dt <= 2.5e-4 s): the least-squares slope, and the order between "
            "each two successive steps, from the largest:\n\n" +
            markdown_table({"scene", "scheme", "observed order", "pairwise orders", "runs"}, order_rows(findings.orders)) +
            "\n";
    page += "![time convergence](accuracy/time_convergence.png)\n\n![surge front](accuracy/surge_front.png)\n\n"
            "![column height](accuracy/column_height.png)\n\n"
            "![surge front of the consistent model against time](accuracy/surge_front_curves.png)\n\n";
    page += "Resting tank (adaptive steps), sampled at 1, 3 and 10 s: layer-averaged pressure against rho0 g (H - y) "
            "at 10 s, the interior pressure gradient over -rho0 g at each time, the swing of E_p from 1 s to 10 s "
            "((max - min) / (2 mean)), and the largest density deviation of the run:\n\n" +
            markdown_table({"case", "h [m]", "spacing [m]", "particles", "RMS error / (rho0 g H) at 10 s",
                            "gradient / (-rho0 g) at 1 s", "at 3 s", "at 10 s", "E_p swing", "max density deviation",
                            "wall [s]"},
                           tank_rows) +
            "\n";
    page += "Resting tank in the consistent model (0.3 m wide, 0.2 m deep, walls of dummy particles, continuity "
            "density with delta = 0.1, water's viscosity, alpha = 0.1, fixed dt = 1e-4 h / 0.01 s): layer-averaged pressure against rho0 g (H - y), RMS "
            "over the layers over rho0 g H, at 1, 2 and 3 s and of the layers' pressures averaged over samples every 0.01 s "
            "from 2 to 3 s:\n\n" +
            markdown_table({"smoothing length / spacing", "h = spacing [m]", "particles", "RMS error / (rho0 g H) at 1 s", "at 2 s", "at 3 s",
                            "averaged over 2 to 3 s", "max density deviation", "wall [s]"},
                           consistent_tank_rows) +
            "\n";
    page += "Energy of the consistent model without dissipation (the droplet with 20 % noise in free space, "
            "summation density, pressure force only, c0 = 20 m/s, to 0.02 s): the largest |E - E(0)| of E = E_k + the stored elastic "
            "energy at whole steps:\n\n" +
            markdown_table({"dt [s]", "steps", "largest |E - E(0)| [J/m]", "over E(0)", "wall [s]"},
                           consistent_energy_rows) +
            "\n";
    page += "Every run (also in accuracy/accuracy.csv):\n\n" + markdown_table(header, rows);
    replace_generated(docs / "accuracy.md", "accuracy-study", page);
    std::fprintf(stderr, "wrote %s\n", (docs / "accuracy.md").c_str());
    return 0;
}

}  // namespace sph::study
