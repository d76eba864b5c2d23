#include "sph/initial_conditions.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

std::vector<Point> grid_block(const GridBlock& block, double spacing, double h) {
    const double x0 = std::max(block.x0, h), x1 = std::min(block.x1, 1.0 - h);
    const double y0 = std::max(block.y0, h), y1 = std::min(block.y1, 1.0 - h);
    const double tolerance = 1e-9 * spacing;
    std::vector<Point> points;
    for (long j = 0; y0 + j * spacing <= y1 + tolerance; ++j) {
        for (long i = 0; x0 + i * spacing <= x1 + tolerance; ++i) {
            points.push_back({x0 + i * spacing, y0 + j * spacing});
        }
    }
    return points;
}

std::vector<Point> grid_disc(const GridDisc& disc, double spacing) {
    const auto reach = static_cast<long>(std::floor(disc.r / spacing)) + 1;
    const double limit = disc.r + 1e-9 * spacing;
    std::vector<Point> points;
    for (long j = -reach; j <= reach; ++j) {
        for (long i = -reach; i <= reach; ++i) {
            const double dx = i * spacing, dy = j * spacing;
            if (std::hypot(dx, dy) <= limit) points.push_back({disc.cx + dx, disc.cy + dy});
        }
    }
    return points;
}

namespace {

// SplitMix64's finaliser: a bijective 64-bit mixer with full avalanche (Steele, Lea, Flood 2014).
std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

}  // namespace

double counter_uniform(std::uint64_t seed, std::uint64_t id, int coordinate) {
    // Chained mixing of the three keys; the golden-ratio increments separate the inputs.
    std::uint64_t z = mix(seed + 0x9e3779b97f4a7c15ULL);
    z = mix(z ^ (id + 0x3c6ef372fe94f82aULL));
    z = mix(z ^ (static_cast<std::uint64_t>(coordinate) + 0xdaa66d2c7ddf743fULL));
    return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;  // 53 random bits onto [-1, 1)
}

std::vector<Point> initial_positions(const Scene& scene) {
    const auto& sources = scene.particles;
    const double h = scene.params.h;
    const double spacing = sources.spacing > 0 ? sources.spacing : h;
    std::vector<Point> points(sources.points.begin(), sources.points.end());
    for (const auto& block : sources.blocks) {
        const auto more = grid_block(block, spacing, h);
        points.insert(points.end(), more.begin(), more.end());
    }
    for (const auto& disc : sources.discs) {
        const auto more = grid_disc(disc, spacing);
        points.insert(points.end(), more.begin(), more.end());
    }
    if (sources.noise > 0) {
        const double amplitude = sources.noise * spacing;
        for (std::size_t id = 0; id < points.size(); ++id) {
            for (int c = 0; c < 2; ++c) points[id][c] += amplitude * counter_uniform(sources.seed, id, c);
        }
    }
    return points;
}

}  // namespace sph
