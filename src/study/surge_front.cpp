// The dam break's column against Martin & Moyce (1952): the surge front and the column's height at
// the wall at each resolution, for both models, and the consistent model's front against time.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "sph/render/chart.hpp"
#include "sph/study/accuracy_parts.hpp"

namespace sph::study {

namespace fs = std::filesystem;

Measurements read_measurements(const fs::path& file) {
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file.string() + ": cannot be read");
    Measurements data;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        double T = 0, Z = 0;
        char comma = 0;
        std::istringstream fields(line);
        if (fields >> T >> comma >> Z && comma == ',') {
            data.T.push_back(T);
            data.Z.push_back(Z);
        }
    }
    if (data.T.empty()) throw std::runtime_error(file.string() + ": no time,value rows");
    return data;
}

// A water column of width a and height 2a in the corner: the front x_max / a against Martin &
// Moyce (1952) at the same T = t sqrt(2 g / a), RMS over the measured points. The particles of a
// column of width a sit at x = h, 2h, ..., a, each standing for a share of width h, so the fluid
// spans [h/2, a + h/2]: measured from its wall side, the front is x_max + h/2 - h/2 = x_max.
// The dam break's noise (5 % of the spacing) breaks the lattice's symmetry, without which a
// column at spacing h never spreads: its horizontal neighbours stay at q = 1, outside the kernel.
// The consistent model's walls of dummy particles put the wall surface half a spacing inside the
// box, where the clamp's wall line puts the fluid's edge: the front is x_max there too.
// By the same count the column's height at the wall is y_max, over the particles within a / 8 of
// the first column (a band of fixed width, so that it holds more columns as h falls), against
// their residual height H / 2a at tau = t sqrt(g / a).
void surge_front(const Measurements& data, const Measurements& heights, const std::vector<double>& resolutions,
                 AccuracyFindings& findings) {
    std::vector<Point>& points = findings.points;
    const double a = 0.1, g = 9.81;
    const double time_scale = std::sqrt(2 * g / a), height_time_scale = std::sqrt(g / a);
    const double T = std::ceil(data.T.back() / time_scale * 1000) / 1000;
    const auto measure = [&](const std::string& study, const std::string& label, const char* scheme, const char* mode,
                             double h, const std::vector<std::string>& model) {
        // Fixed mode keeps the coursework's acoustic number (dt = 1e-4 at h = 0.01).
        const double dt = std::string(mode) == "fixed" ? 1e-4 * h / 0.01 : 1e-3;
        std::vector<double> times, fronts, height_times, column;
        const auto track = [&](const Simulation& s) {
            const Particles all = s.gather();
            times.push_back(s.time() * time_scale);
            fronts.push_back(*std::max_element(all.x.begin(), all.x.end()) / a);
            const double band = *std::min_element(all.x.begin(), all.x.end()) + a / 8;
            double top = 0;
            for (std::size_t i = 0; i < all.size(); ++i) {
                if (all.x[i] <= band) top = std::max(top, all.y[i]);
            }
            height_times.push_back(s.time() * height_time_scale);
            column.push_back(top / (2 * a));
        };
        const Scene scene = load_scene("dam-break", with({"--block", "0 0.1 0 0.2", "--h", number(h, 17), "--dt",
                                                          number(dt, 17), "--T", number(T, 17), "--dt-mode", mode,
                                                          "--scheme", scheme},
                                                         model));
        Point p{study, label, scheme, mode, h, {}, NAN};
        p.result = run_scene(scene, track);
        Point height = p;
        height.study = column_height_study_of(study);
        if (p.result.stable) {
            p.error = rms_against(times, fronts, data);
            height.error = rms_against(height_times, column, heights);
            if (study == consistent_surge_study && std::string(mode) == "fixed") {
                FrontCurve curve{h, std::move(times), std::move(fronts)};
                compare_front(curve, data);
                findings.fronts.push_back(std::move(curve));
            }
        }
        log_point(p);
        log_point(height);
        points.push_back(std::move(p));
        points.push_back(std::move(height));
    };
    // The coursework's fluid (mu = 1 Pa s) with both schemes, and water's viscosity (1e-3 Pa s).
    const std::pair<const char*, const char*> variants[] = {
        {scheme_names[0], "1"}, {scheme_names[1], "1"}, {scheme_names[0], "0.001"}};
    for (const auto& [scheme, mu] : variants) {
        for (const char* mode : {"fixed", "adaptive"}) {
            for (const double h : resolutions) {
                measure(surge_study, std::string("column, mu = ") + mu, scheme, mode, h, {"--mu", mu});
            }
        }
    }
    // The consistent model with water's viscosity on walls of dummy particles.
    for (const char* mode : {"fixed", "adaptive"}) {
        for (const double h : resolutions) {
            measure(consistent_surge_study, "column, consistent model, mu = 0.001", scheme_names[1], mode, h,
                    {"--model", "consistent", "--walls", "dummy-particles", "--mu", "0.001"});
        }
    }
}

void draw_front_curves(const std::vector<FrontCurve>& curves, const Measurements& data, const fs::path& file) {
    render::Chart chart;
    chart.width = 1440;
    chart.height = 810;
    chart.title = "surge front of the consistent model against Martin & Moyce (1952)";
    chart.x_title = "T = t sqrt(2 g / a)";
    chart.y_title = "x_front / a";
    for (std::size_t k = 0; k < curves.size(); ++k) {
        chart.series.push_back({"h = " + number(curves[k].h, 3) + " m", curves[k].T, curves[k].Z, colour_of(k),
                                render::Series::line, render::Series::circle, 2.0f});
    }
    chart.series.push_back({"Martin & Moyce (1952)", data.T, data.Z, {0, 0, 0}, render::Series::points,
                            render::Series::circle, 8.0f});
    render::draw_chart(chart, file);
}

}  // namespace sph::study
