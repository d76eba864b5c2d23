#include "sph/study/study.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sph/parallel/comm.hpp"
#include "sph/io/run_config.hpp"

namespace sph::study {

Scene load_scene(const std::string& case_name, const std::vector<std::string>& overrides) {
    std::vector<std::string> args = {"--case", case_name};
    args.insert(args.end(), overrides.begin(), overrides.end());
    return load_run_config(args).scene;
}

RunResult run_scene(const Scene& scene, const SampleHook& at_sample) {
    using Clock = std::chrono::steady_clock;
    SerialComm serial;
    RunResult result;
    double hook_seconds = 0.0;
    const auto hook = [&](const Simulation& simulation) {
        if (!at_sample) return;
        const auto start = Clock::now();
        at_sample(simulation);
        hook_seconds += std::chrono::duration<double>(Clock::now() - start).count();
    };
    const auto start = Clock::now();
    Simulation simulation(scene, serial);
    const double initial = simulation.energies().total;
    const double scale = simulation.energy_scale() > 0 ? simulation.energy_scale() : 1.0;
    hook(simulation);
    try {
        while (!simulation.finished()) {
            simulation.step();
            if (!simulation.clock().at_output) continue;
            // Measured as the blow-up test does: above the baseline after step 1 and its elastic energy.
            const auto& baseline = simulation.energy_baseline();
            const double reference = baseline.set ? baseline.total + baseline.elastic : initial;
            result.max_energy_growth =
                std::max(result.max_energy_growth, (simulation.energies().total - reference) / scale);
            hook(simulation);
        }
    } catch (const Unstable& unstable) {
        result.failure = unstable.what();
    }
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count() - hook_seconds;
    result.stable = result.failure.empty();
    result.steps = simulation.steps_done();
    result.final_state = simulation.gather();
    result.record = simulation.step_record();
    result.proxies = simulation.error_proxies();
    return result;
}

double rms_distance(const Particles& a, const Particles& b) {
    if (a.size() != b.size()) throw std::logic_error("rms_distance: different particle counts");
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double dx = a.x[i] - b.x[i], dy = a.y[i] - b.y[i];
        sum += dx * dx + dy * dy;
    }
    return a.size() > 0 ? std::sqrt(sum / static_cast<double>(a.size())) : 0.0;
}

double free_fall_deviation(const std::string& scheme, double T) {
    const Scene scene = load_scene("one-particle", {"--T", number(T, 17), "--scheme", scheme});
    const double y0 = scene.particles.points.at(0)[1], g = scene.params.g, dt = scene.params.dt;
    double worst = 0;
    run_scene(scene, [&](const Simulation& s) {
        const double n = static_cast<double>(s.steps_done());
        worst = std::max(worst, std::abs(s.gather().y[0] - (y0 - g * dt * dt * n * n / 2)));
    });
    return worst;
}

double observed_order(const std::vector<double>& steps, const std::vector<double>& errors) {
    const std::size_t n = std::min(steps.size(), errors.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = std::log(steps[i]), y = std::log(errors[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    const double denominator = static_cast<double>(n) * sxx - sx * sx;
    return n >= 2 && denominator > 0 ? (static_cast<double>(n) * sxy - sx * sy) / denominator : 0.0;
}

void write_csv(const std::filesystem::path& file, const Row& header, const std::vector<Row>& rows) {
    std::ofstream out(file);
    const auto line = [&out](const Row& row) {
        for (std::size_t c = 0; c < row.size(); ++c) {
            const bool quote = row[c].find_first_of(",\"") != std::string::npos;
            out << (c ? "," : "") << (quote ? "\"" : "") << row[c] << (quote ? "\"" : "");
        }
        out << '\n';
    };
    line(header);
    for (const Row& row : rows) line(row);
    if (!out) throw std::runtime_error(file.string() + ": write failed");
}

std::string markdown_table(const Row& header, const std::vector<Row>& rows) {
    std::ostringstream out;
    const auto line = [&out](const Row& row) {
        out << '|';
        for (const auto& cell : row) out << ' ' << cell << " |";
        out << '\n';
    };
    line(header);
    out << '|';
    for (std::size_t c = 0; c < header.size(); ++c) out << " --- |";
    out << '\n';
    for (const Row& row : rows) line(row);
    return out.str();
}

std::string number(double value, int digits) {
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    std::ostringstream out;
    out.precision(digits);
    out << value;
    return out.str();
}

void replace_generated(const std::filesystem::path& page, const std::string& name, const std::string& content) {
    std::string text;
    if (std::ifstream in(page); in) {
        std::ostringstream all;
        all << in.rdbuf();
        text = all.str();
    }
    const std::string begin = "<!-- generated: " + name + " -->", end = "<!-- end: " + name + " -->";
    const std::string block = begin + "\n" + content + (content.ends_with('\n') ? "" : "\n") + end;
    const auto from = text.find(begin), to = text.find(end);
    if (from != std::string::npos && to != std::string::npos && to > from) {
        text.replace(from, to + end.size() - from, block);
    } else {
        text += (text.empty() || text.ends_with("\n\n") ? "" : "\n") + block + "\n";
    }
    std::ofstream out(page);
    out << text;
    if (!out) throw std::runtime_error(page.string() + ": write failed");
}

std::string machine_note() {
    std::string cpu = "unknown processor";
    std::ifstream info("/proc/cpuinfo");
    for (std::string line; std::getline(info, line);) {
        if (line.rfind("model name", 0) == 0) {
            cpu = line.substr(line.find(':') + 2);
            break;
        }
    }
    // No date: a rerun on the same machine writes the same note.
    return std::string("Generated by a ") + SPH_BUILD_TYPE + " build on " + cpu + " (" +
           std::to_string(std::thread::hardware_concurrency()) + " cores), one rank.";
}

}  // namespace sph::study
