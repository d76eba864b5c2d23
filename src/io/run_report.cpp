#include "sph/io/run_report.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "sph/data/names.hpp"
#include "sph/io/files.hpp"
#include "sph/io/frame_colours.hpp"
#include "sph/model/consistent_model.hpp"

namespace sph {

void RunReport::observe(const RunView& run) {
    // From the start, so that a run that is killed leaves a run.json that says it did not end.
    write(run, "running");
}

void RunReport::finish(const RunView& run) {
    write(run, !run.failure().empty() ? "failed"
               : run.went_unstable()   ? "unstable"
               : run.interrupted()     ? "interrupted"
                                       : "completed");
}

std::string RunReport::checkpoint(const RunView& run) {
    write(run, "running");
    return {};
}

void RunReport::resume(const RunView& run, const std::string&) {
    restart_steps_ = run.clock().steps;
    restart_time_ = run.clock().time;
    write(run, "running");
}

void RunReport::write(const RunView& run, const char* outcome) {
    const ErrorProxies proxies = run.error_proxies();  // collective
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    // Every rank's stage times (collective), to see where ranks wait for each other.
    const auto per_rank = run.stage_seconds_per_rank();
    const ExchangeTraffic traffic = run.exchange_traffic();  // collective
    if (!run.writes_files()) return;
    const Scene& scene = run.scene();
    const ModelParams& p = scene.params;
    // The steps this process took: a restarted run counts from its checkpoint.
    const double particle_steps = static_cast<double>(run.particle_count()) * (run.clock().steps - restart_steps_);

    nlohmann::ordered_json report;
    report["program"] = {{"version", provenance_.version},     {"commit", provenance_.commit},
                         {"build_type", provenance_.build_type}, {"rendering", provenance_.rendering},
                         {"mpi", provenance_.mpi}};
    report["command_line"] = provenance_.command_line;
    report["host"] = provenance_.host;
    report["scene"] = scene.name;
    report["case_file"] = scene.source_file;
    report["box"] = {{"x0", scene.box.x0}, {"x1", scene.box.x1}, {"y0", scene.box.y0}, {"y1", scene.box.y1}};
    report["parameters"] = {{"k", p.k}, {"rho0", p.rho0}, {"mu", p.mu}, {"g", p.g},
                            {"h", p.h}, {"e", p.e},       {"dt", p.dt}, {"T", p.T}};
    report["model"] = std::string(to_string(scene.model));
    if (scene.model == Model::consistent) {
        report["consistent_model"] = {{"c0", scene.consistent.c0},
                                      {"alpha", scene.consistent.alpha},
                                      {"background_pressure", scene.consistent.background_pressure},
                                      {"wall_slip", std::string(to_string(scene.consistent.wall_slip))},
                                      {"density", std::string(to_string(scene.consistent.density))},
                                      {"delta", scene.consistent.delta},
                                      {"smoothing_ratio", scene.consistent.smoothing_ratio},
                                      {"smoothing_length", smoothing_length(scene)},
                                      {"support_radius", support_radius(scene)}};
    }
    report["walls"] = std::string(to_string(scene.walls));
    // How the frames look, for whoever draws the series again (scripts/paraview/open-run.py).
    report["frames"] = {{"color_by", std::string(to_string(scene.visuals.color_by))},
                        {"unit", std::string(unit_of(scene.visuals.color_by))},
                        {"colormap", std::string(to_string(scene.visuals.colormap))},
                        {"width", scene.visuals.width},
                        {"height", scene.visuals.height},
                        {"h", scene.params.h},
                        {"above_range_colour", above_range_colour(scene.visuals.colormap)},
                        {"below_range_colour", below_range_colour(scene.visuals.colormap)}};
    report["dt_mode"] = std::string(to_string(scene.stepping.mode));
    report["dt_max"] = scene.stepping.dt_max;
    report["scheme"] = std::string(to_string(scene.stepping.scheme));
    auto terms = nlohmann::json::array();
    for (const auto& [term, word] : Names<Term>::words) {
        if (scene.terms.has(term)) terms.push_back(word);
    }
    report["terms"] = terms;
    report["particles"] = run.particle_count();
    if (scene.exclude) report["excluded_particles"] = run.excluded_total();
    report["mass"] = run.mass();
    report["ranks"] = run.ranks();
    report["threads_per_rank"] = run.threads_per_rank();
    const LoadBalance& balance = run.load_balance();
    auto row_cuts = nlohmann::json::array();  // per strip
    for (int s = 0; s < run.decomposition().strips(); ++s) row_cuts.push_back(run.decomposition().row_cuts(s));
    report["load_imbalance"] = {{"mean", balance.mean_imbalance},
                                {"last", balance.last_imbalance},
                                {"rebalances", balance.rebalances},
                                {"halo_fraction", balance.halo_fraction},
                                {"strips", run.decomposition().strips()},
                                {"blocks_per_strip", run.decomposition().blocks_per_strip()},
                                {"column_cuts", run.decomposition().column_cuts()},
                                {"row_cuts", row_cuts}};
    const auto steps_taken = static_cast<double>(std::max(1L, run.clock().steps - restart_steps_));
    // Per step: the exchanges with the neighbours alone, summed over the ranks; those with every
    // rank (the first share-out, moved cuts) are rare and large, so they are counted apart.
    report["exchanges"] = {{"count", traffic.exchanges},
                           {"with_every_rank", traffic.all_rank_exchanges},
                           {"bytes_with_every_rank", traffic.all_rank_bytes},
                           {"messages_per_step", static_cast<double>(traffic.messages) / steps_taken},
                           {"bytes_per_step", static_cast<double>(traffic.bytes) / steps_taken}};
    report["outcome"] = outcome;
    if (run.went_unstable()) report["instability"] = run.instability();
    if (!run.failure().empty()) report["failure"] = run.failure();
    if (!restarted_from_.empty()) {
        report["restarted_from"] = {{"checkpoint", restarted_from_.string()},
                                    {"steps", restart_steps_},
                                    {"simulated_time_s", restart_time_}};
    }
    report["steps"] = run.clock().steps;
    report["simulated_time_s"] = run.clock().time;
    report["wall_time_s"] = wall;
    report["particle_steps_per_second"] = wall > 0 ? particle_steps / wall : 0.0;
    const auto stage_table = [](const std::vector<std::pair<std::string, double>>& stages) {
        auto table = nlohmann::ordered_json::object();
        for (const auto& [name, seconds] : stages) table[name] = seconds;
        return table;
    };
    report["stage_seconds"] = stage_table(run.stage_seconds());
    if (per_rank.size() > 1) {
        auto ranks = nlohmann::ordered_json::array();
        for (const auto& stages : per_rank) ranks.push_back(stage_table(stages));
        report["stage_seconds_per_rank"] = ranks;
    }
    const StepRecord& record = run.step_record();
    const auto range = [&](const StepRecord::Range& r) {
        nlohmann::ordered_json out;
        if (r.min == no_limit) return nlohmann::ordered_json(nullptr);
        out["min"] = r.min;
        out["max"] = r.max;
        out["mean"] = r.mean();
        return out;
    };
    auto limits = nlohmann::ordered_json::object();
    const StabilityCoefficients& coefficients = stability_coefficients_of(run.scene().model);
    for (int which = 0; which < limit_count; ++which) {
        limits[limit_names[which]] = {{"coefficient", coefficients.of(which)},
                                      {"limit_s", range(record.limit_range(which))},
                                      {"largest_dt_over_limit", record.largest_number(which)},
                                      {"steps_it_set_dt", record.binding_steps(which)}};
    }
    limits["dt_s"] = range(record.dt_range());
    if (run.first_excess().step >= 0) limits["first_excess"] = run.first_excess().message(coefficients);
    report["time_step_limits"] = limits;
    report["error_proxies"] = {{"max_density_deviation", proxies.max_density_deviation},
                               {"mean_density_deviation", proxies.mean_density_deviation},
                               {"wall_energy_removed", proxies.wall_energy_removed},
                               {"max_speed", proxies.max_speed},
                               {"max_mach_number", p.k > 0 ? proxies.max_speed / std::sqrt(p.k) : 0.0}};
    const Energies& e = run.energies();
    report["initial_elastic_energy"] = run.initial_elastic_energy();
    report["energy_check"] = {{"baseline_total", run.energy_baseline().total},
                              {"baseline_elastic", run.energy_baseline().elastic},
                              {"energy_scale", run.energy_scale()},
                              {"tolerance", run.scene().stepping.blow_up_energy}};
    report["final_energies"] = {{"kinetic", e.kinetic}, {"potential", e.potential}, {"total", e.total}};
    auto rendering = nlohmann::ordered_json::object();
    rendering["mode"] = visuals_.render_mode();
    for (const auto& [name, value] : visuals_.statistics()) rendering[name] = value;
    report["rendering"] = rendering;

    // Names and paths come from the user and need not be UTF-8: such bytes become U+FFFD (as
    // valid_utf8 does) rather than end a finished run with a JSON error.
    write_atomically(path_, report.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n');
}

}  // namespace sph
