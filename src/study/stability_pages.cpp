// docs/stability.md's generated sections, drawn from the map's CSV files: a section and a figure
// per scene and model, and the summary over all of them that the coefficients of time_step.hpp
// are chosen from.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sph/data/names.hpp"
#include "sph/render/chart.hpp"
#include "sph/study/stability_parts.hpp"
#include "sph/study/study.hpp"

namespace sph::study {
namespace {

namespace fs = std::filesystem;

const Row csv_header = {"scene", "model", "h", "geometry", "line", "key", "value", "dt", "outcome", "reason",
                        "departure_over_spacing", "departure_threshold", "acoustic_number", "viscous_number", "force_number", "grid_limit",
                        "speed_over_reference", "density_over_rho0", "energy_growth", "steps"};

Model model_of(const std::string& name) { return from_word<Model>(name).value_or(Model::coursework); }

// The run's largest dt over the bound the coefficients in use set: above 1, beyond the bound.
double over_bound(const MapRun& run) {
    const StabilityCoefficients& coefficients = stability_coefficients_of(model_of(run.model));
    double worst = 0.0;
    for (int which = 0; which < limit_count; ++which) worst = std::max(worst, run.numbers[which] / coefficients.of(which));
    return worst;
}

// Whether the acoustic (0) or the viscous (1) limit is the nearer one to the run's dt, on the
// coefficients in use: the one whose bound it is judged against.
int binding_index(const MapRun& run) {
    const StabilityCoefficients& coefficients = stability_coefficients_of(model_of(run.model));
    return run.numbers[1] / coefficients.of(1) > run.numbers[0] / coefficients.of(0) ? 1 : 0;
}

// The runs of one value of one sweep at one h: its largest stable run below its first unstable one.
struct Line {
    const MapRun* reference = nullptr;
    const MapRun* largest_stable = nullptr;
    const MapRun* first_unstable = nullptr;
};

std::vector<Line> lines_of(const std::vector<MapRun>& runs) {
    std::vector<Line> lines;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        if (runs[i].outcome == "reference") {
            lines.push_back({&runs[i]});
            continue;
        }
        if (lines.empty()) throw std::runtime_error("stability map CSV: a run before its reference");
        Line& line = lines.back();
        if (runs[i].outcome == "stable" && !line.first_unstable) line.largest_stable = &runs[i];
        if (runs[i].outcome == "unstable" && !line.first_unstable) line.first_unstable = &runs[i];
    }
    return lines;
}

std::string numbers_of(const MapRun* run) {
    if (!run) return "-";
    return number(run->numbers[0], 3) + " / " + number(run->numbers[1], 3) + " / " + number(run->numbers[2], 3);
}

std::string where_of(const MapRun& run) {
    return "`" + run.scene + "`, h = " + number(run.h) + ", " + run.key + " = " + number(run.value, 3);
}

std::string coefficients_text(Model model) {
    const StabilityCoefficients& coefficients = stability_coefficients_of(model);
    std::string text;
    for (int which = 0; which < limit_count; ++which) {
        text += std::string(which > 0 ? ", " : "") + limit_names[which] + " " + number(coefficients.of(which));
    }
    return text;
}

std::string section_of(const std::vector<MapRun>& runs, const std::string& figure) {
    const MapRun& first = runs.front();
    std::vector<Row> rows;
    for (const Line& line : lines_of(runs)) {
        const MapRun& any = *line.reference;
        rows.push_back({number(any.h) + (any.geometry != 1 ? " (case x " + number(any.geometry) + ")" : ""),
                        any.key + " = " + number(any.value, 3) + (any.line == "mu-soft" ? " (soft fluid, k = 20)" : ""),
                        any.grid_limit,
                        line.largest_stable ? number(line.largest_stable->dt, 3) : "-", numbers_of(line.largest_stable),
                        line.largest_stable ? number(line.largest_stable->departure, 2) + " of " +
                                                  number(line.largest_stable->departure_threshold, 2)
                                            : "-",
                        line.first_unstable ? number(line.first_unstable->dt, 3) : "-", numbers_of(line.first_unstable),
                        line.first_unstable ? line.first_unstable->reason
                        : line.largest_stable ? "none unstable up to the grid's end"
                                              : "the grid's first dt is beyond T / 50",
                        line.first_unstable ? number(over_bound(*line.first_unstable), 3) : "-"});
    }
    return "Scene `" + first.scene + "`, model " + first.model + ", every run to the same T; dt counted in the limit "
           "that is smaller at rest (the table's third column). Numbers are dt over the smallest value of each limit "
           "in the reference run (acoustic / viscous / force); departure is the RMS distance from the reference run at T, in particle "
           "spacings, of the threshold beyond which the line's runs count as unstable; the last column is the first unstable run's dt over the bound of the coefficients in use (" +
           coefficients_text(model_of(first.model)) + ").\n\n" +
           markdown_table({"h [m]", "sweep", "dt in", "largest stable dt [s]", "its numbers", "its departure",
                           "first unstable dt [s]", "its numbers", "why", "over the bound"},
                          rows) +
           "\n![" + first.scene + ", " + first.model + "](stability/" + figure + ")\n";
}

void draw_figure(const std::vector<MapRun>& runs, const fs::path& file) {
    const MapRun& first = runs.front();
    render::Chart chart;
    chart.title = first.scene + ", " + first.model + " model: where the runs went unstable";
    // Each line's runs on the limit its first unstable run was nearer, on the coefficients in use.
    chart.x_title = "h [m]";
    chart.y_title = "dt / limit";
    chart.log_x = chart.log_y = true;
    using render::Series;
    std::array<Series, 2> stable = {
        Series{"acoustic: largest stable", {}, {}, {30, 150, 60}, Series::points, Series::circle, 3.0f},
        Series{"viscous: largest stable", {}, {}, {40, 90, 200}, Series::points, Series::circle, 3.0f}};
    std::array<Series, 2> unstable = {
        Series{"acoustic: first unstable", {}, {}, {210, 40, 40}, Series::points, Series::cross, 3.0f},
        Series{"viscous: first unstable", {}, {}, {230, 140, 20}, Series::points, Series::cross, 3.0f}};
    double h_min = no_limit, h_max = 0.0;
    for (const Line& line : lines_of(runs)) {
        const MapRun* judged = line.first_unstable ? line.first_unstable : line.largest_stable;
        for (const MapRun* run : {line.largest_stable, line.first_unstable}) {
            if (!run) continue;
            const int which = binding_index(*judged);
            auto& series = run == line.first_unstable ? unstable[which] : stable[which];
            series.x.push_back(run->h);
            series.y.push_back(run->numbers[which]);
            h_min = std::min(h_min, run->h);
            h_max = std::max(h_max, run->h);
        }
    }
    const StabilityCoefficients& coefficients = stability_coefficients_of(model_of(first.model));
    chart.series = {stable[0], unstable[0], stable[1], unstable[1]};
    for (int which = 0; which < 2; ++which) {
        chart.series.push_back({"1.5 x the " + std::string(limit_names[which]) + " coefficient",
                                {h_min, h_max},
                                {1.5 * coefficients.of(which), 1.5 * coefficients.of(which)},
                                which == 0 ? render::Colour{120, 20, 20} : render::Colour{150, 90, 10},
                                Series::line});
    }
    render::draw_chart(chart, file);
}

// What the maps of one model showed, at every h, and how the coefficients in use stand.
std::string model_summary(Model model, const std::vector<const std::vector<MapRun>*>& maps) {
    struct AtH {
        const MapRun* smallest[2] = {nullptr, nullptr};  ///< first unstable, per grid limit
        const MapRun* closest = nullptr;                 ///< first unstable with the smallest margin
    };
    std::map<double, AtH> at_h;
    const MapRun* closest = nullptr;
    int lines = 0, unstable_lines = 0;
    for (const auto* runs : maps) {
        for (const Line& line : lines_of(*runs)) {
            ++lines;
            const MapRun* run = line.first_unstable;
            if (!run) continue;
            ++unstable_lines;
            AtH& entry = at_h[run->h];
            const int which = binding_index(*run);
            if (!entry.smallest[which] || run->numbers[which] < entry.smallest[which]->numbers[which]) {
                entry.smallest[which] = run;
            }
            if (!entry.closest || over_bound(*run) < over_bound(*entry.closest)) entry.closest = run;
            if (!closest || over_bound(*run) < over_bound(*closest)) closest = run;
        }
    }
    std::vector<Row> rows;
    for (const auto& [h, entry] : at_h) {
        Row row = {number(h)};
        for (int which = 0; which < 2; ++which) {
            const MapRun* run = entry.smallest[which];
            row.push_back(run ? number(run->numbers[which], 3) + " (" + where_of(*run) + ")" : "-");
        }
        row.push_back(number(over_bound(*entry.closest), 3) + " (" + where_of(*entry.closest) + ")");
        rows.push_back(row);
    }
    std::string text = "**" + std::string(model == Model::consistent ? "Consistent" : "Coursework") + " model.** " +
                       std::to_string(unstable_lines) + " of " + std::to_string(lines) +
                       " lines of runs reached an unstable run. The smallest dt / limit at which they did, per h, "
                       "for the runs nearer their acoustic bound and those nearer their viscous one, and the "
                       "first unstable run closest to the bound of the coefficients in use (" +
                       coefficients_text(model) + "):\n\n" +
                       markdown_table({"h [m]", "first unstable, acoustic number", "first unstable, viscous number",
                                       "smallest dt over the bound"},
                                      rows);
    if (closest) {
        const double margin = over_bound(*closest);
        text += "\nThe coefficients in use leave a margin of " + number(margin, 3) + " below every first unstable run (" +
                (margin >= 1.5 ? "at least the 1.5 asked for" : "LESS than the 1.5 asked for") + ").\n";
    }
    return text;
}

// How the blow-up thresholds of sph-vis, all off in the map's runs, would have judged them.
std::string thresholds_summary(const std::vector<const std::vector<MapRun>*>& maps) {
    const Stepping defaults;
    double departure = 0, floor = 0, speed = 0, density = 0, growth = 0;
    int stable = 0, false_alarms = 0, unstable = 0, caught = 0;
    double alarm_over_bound = no_limit;  ///< the smallest dt over the bound of a stable run the energy test stops
    for (const auto* runs : maps) {
        for (const MapRun& run : *runs) {
            if (run.outcome == "stable") {
                ++stable;
                departure = std::max(departure, run.departure / run.departure_threshold);
                floor = std::max(floor, run.departure_threshold / departure_limit);
                speed = std::max(speed, run.speed_ratio);
                density = std::max(density, run.density_ratio);
                growth = std::max(growth, run.energy_growth);
                if (run.energy_growth > defaults.blow_up_energy) {
                    ++false_alarms;
                    alarm_over_bound = std::min(alarm_over_bound, over_bound(run));
                }
            } else if (run.outcome == "unstable") {
                ++unstable;
                if (run.energy_growth > defaults.blow_up_energy || run.speed_ratio > defaults.blow_up_speed ||
                    run.density_ratio > defaults.blow_up_density || run.reason == "non-finite") {
                    ++caught;
                }
            }
        }
    }
    return "**Blow-up thresholds.** Over the " + std::to_string(stable) + " stable runs the largest departure was " +
           number(departure, 2) + " of its line's threshold (lines' floors up to " + number(floor, 2) +
           " spacings), the largest speed " + number(speed, 3) + " times the reference speed (`blow-up-speed`: " +
           number(defaults.blow_up_speed) + "), the largest density " + number(density, 3) + " rho0 (`blow-up-density`: " +
           number(defaults.blow_up_density) + ") and the largest energy growth " + number(100 * growth, 3) +
           " % of the energy scale (`blow-up-energy`: " + number(100 * defaults.blow_up_energy) + " %); " +
           std::to_string(false_alarms) + " stable runs grew beyond it" +
           (false_alarms > 0 ? ", each at a dt at least " + number(alarm_over_bound, 3) + " times the bound" : "") +
           ". Of the " + std::to_string(unstable) +
           " unstable runs, " + std::to_string(caught) +
           " went non-finite or crossed one of the three thresholds before T; the others only departed.\n";
}

}  // namespace

void write_map_csv(const fs::path& file, const std::vector<MapRun>& runs) {
    std::vector<Row> rows;
    for (const MapRun& r : runs) {
        rows.push_back({r.scene, r.model, number(r.h, 6), number(r.geometry, 6), r.line, r.key, number(r.value, 6),
                        number(r.dt, 6), r.outcome, r.reason, number(r.departure, 4), number(r.departure_threshold, 4),
                        number(r.numbers[0], 4),
                        number(r.numbers[1], 4), number(r.numbers[2], 4), r.grid_limit, number(r.speed_ratio, 4),
                        number(r.density_ratio, 4), number(r.energy_growth, 4), std::to_string(r.steps)});
    }
    write_csv(file, csv_header, rows);
}

std::vector<MapRun> read_map_csv(const fs::path& file) {
    std::ifstream in(file);
    std::string text;
    if (!std::getline(in, text)) throw std::runtime_error(file.string() + ": empty");
    std::vector<MapRun> runs;
    while (std::getline(in, text)) {
        std::vector<std::string> cells;
        std::stringstream line(text);
        for (std::string cell; std::getline(line, cell, ',');) cells.push_back(cell);
        if (text.ends_with(',')) cells.emplace_back();
        if (cells.size() != csv_header.size()) {
            throw std::runtime_error(file.string() + ": a line of " + std::to_string(cells.size()) + " fields, expected " +
                                     std::to_string(csv_header.size()));
        }
        const auto real = [&](int c) { return std::stod(cells[c]); };
        MapRun r{cells[0], cells[1], real(2),  real(3),  cells[4],  cells[5],
                 real(6),  real(7),  cells[8], cells[9], real(10), real(11),
                 {real(12), real(13), real(14)}, cells[15], real(16), real(17), real(18), std::stol(cells[19])};
        runs.push_back(r);
    }
    return runs;
}

void write_stability_pages(const fs::path& docs) {
    std::vector<std::pair<std::string, std::vector<MapRun>>> maps;
    for (const auto& entry : fs::directory_iterator(docs / "stability")) {
        if (entry.path().extension() == ".csv") maps.emplace_back(entry.path().stem().string(), read_map_csv(entry.path()));
    }
    std::sort(maps.begin(), maps.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const fs::path page = docs / "stability.md";
    std::map<Model, std::vector<const std::vector<MapRun>*>> by_model;
    for (const auto& [stem, runs] : maps) {
        if (runs.empty()) continue;
        draw_figure(runs, docs / "stability" / (stem + ".png"));
        replace_generated(page, "stability map of " + stem, section_of(runs, stem + ".png"));
        by_model[model_of(runs.front().model)].push_back(&runs);
    }
    std::string summary;
    std::vector<const std::vector<MapRun>*> all;
    for (const auto& [model, model_maps] : by_model) {
        summary += model_summary(model, model_maps) + "\n";
        all.insert(all.end(), model_maps.begin(), model_maps.end());
    }
    summary += thresholds_summary(all);
    replace_generated(page, "stability summary", summary);
}

}  // namespace sph::study
