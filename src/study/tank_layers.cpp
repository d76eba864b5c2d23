#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sph/study/accuracy_parts.hpp"

namespace sph::study {

void log_point(const Point& p) {
    std::fprintf(stderr, "  %-22s %-13s %-9s %-12s %-9.4g error %-10.4g %8.2f s %s\n", p.study.c_str(), p.scheme.c_str(),
                 p.mode.c_str(), p.scene.c_str(), p.resolution, p.error, p.result.wall_seconds,
                 p.result.stable ? "" : p.result.failure.substr(0, 60).c_str());
}

double add_to_layers(const Particles& all, double spacing, Layers& layers) {
    double top = 0;
    for (std::size_t i = 0; i < all.size(); ++i) {
        auto& layer = layers[std::lround(all.y[i] / spacing)];
        layer.first += all.p[i];
        layer.second += 1;
        top = std::max(top, all.y[i]);
    }
    return top;
}

std::array<double, 2> profile_error(const Layers& layers, double H, double spacing, double rho0, double g) {
    double sum = 0, sy = 0, sp = 0, syy = 0, syp = 0, n = 0;
    for (const auto& [index, layer] : layers) {
        const double y = static_cast<double>(index) * spacing, mean = layer.first / layer.second;
        sum += std::pow(mean - rho0 * g * (H - y), 2);
        // The interior: away from the floor and the free surface by two layers.
        if (y < 2.5 * spacing || y > H - 2.5 * spacing) continue;
        sy += y, sp += mean, syy += y * y, syp += y * mean, n += 1;
    }
    const double error = std::sqrt(sum / static_cast<double>(layers.size())) / (rho0 * g * H);
    return {error, n >= 2 ? (n * syp - sy * sp) / (n * syy - sy * sy) / (-rho0 * g) : NAN};
}

std::array<double, 2> tank_profile(const Particles& all, double spacing, double rho0, double g) {
    Layers layers;
    const double top = add_to_layers(all, spacing, layers);
    return profile_error(layers, top + spacing / 2, spacing, rho0, g);
}

void end_row(Row row, const Point& p, std::vector<Row>& rows) {
    row.push_back(number(p.result.proxies.max_density_deviation, 3));
    row.push_back(number(p.result.wall_seconds, 3));
    rows.push_back(std::move(row));
    log_point(p);
}

}  // namespace sph::study
