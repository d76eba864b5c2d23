#include "sph/model/initial_conditions.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

namespace {

// Points lo + i s, i = 0, 1, ... while <= hi (tolerance 1e-9 s): how many there are.
long axis_count(double lo, double hi, double spacing) {
    const double tolerance = 1e-9 * spacing;
    long n = 0;
    while (lo + static_cast<double>(n) * spacing <= hi + tolerance) ++n;
    return n;
}

// Row j of a grid disc holds the points i with |(i s, j s)| <= limit: i in [-m, m], or none (-1).
long disc_row_reach(const GridDisc& disc, double spacing, long j, long reach) {
    const double limit = disc.r + 1e-9 * spacing;
    const auto inside = [&](long i) { return std::hypot(i * spacing, j * spacing) <= limit; };
    if (!inside(0)) return -1;
    long lo = 0, hi = reach;  // inside(lo); the answer lies in [lo, hi]
    while (lo < hi) {
        const long mid = lo + (hi - lo + 1) / 2;
        if (inside(mid))
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

struct BlockAxes {
    double x0, y0;
    long columns, rows;
};

BlockAxes block_axes(const GridBlock& block, double spacing, double h, const Domain& box) {
    const double x0 = std::max(block.x0, box.x0 + h), x1 = std::min(block.x1, box.x1 - h);
    const double y0 = std::max(block.y0, box.y0 + h), y1 = std::min(block.y1, box.y1 - h);
    return {x0, y0, axis_count(x0, x1, spacing), axis_count(y0, y1, spacing)};
}

long disc_reach(const GridDisc& disc, double spacing) {
    return static_cast<long>(std::floor(disc.r / spacing)) + 1;
}

// The points i in [first, last] of row j of a grid disc, clipped to the walls as blocks are (h
// inside the box's sides, tolerance 1e-9 s): a disc reaching past a wall keeps the part inside.
// Empty when first > last.
struct DiscRow {
    long first, last;
    double y;
};

DiscRow disc_row(const GridDisc& disc, double spacing, double h, const Domain& box, long j, long reach) {
    const double tolerance = 1e-9 * spacing;
    const double y = disc.cy + j * spacing;
    const long m = disc_row_reach(disc, spacing, j, reach);
    if (m < 0 || y < box.y0 + h - tolerance || y > box.y1 - h + tolerance) return {1, 0, y};
    long first = -m, last = m;
    while (first <= last && disc.cx + first * spacing < box.x0 + h - tolerance) ++first;
    while (first <= last && disc.cx + last * spacing > box.x1 - h + tolerance) --last;
    return {first, last, y};
}

}  // namespace

std::vector<Point> grid_block(const GridBlock& block, double spacing, double h, const Domain& box) {
    const BlockAxes axes = block_axes(block, spacing, h, box);
    std::vector<Point> points;
    points.reserve(static_cast<std::size_t>(axes.columns * axes.rows));
    for (long j = 0; j < axes.rows; ++j) {
        for (long i = 0; i < axes.columns; ++i) points.push_back({axes.x0 + i * spacing, axes.y0 + j * spacing});
    }
    return points;
}

std::vector<Point> grid_disc(const GridDisc& disc, double spacing, double h, const Domain& box) {
    const long reach = disc_reach(disc, spacing);
    std::vector<Point> points;
    for (long j = -reach; j <= reach; ++j) {
        const DiscRow row = disc_row(disc, spacing, h, box, j, reach);
        for (long i = row.first; i <= row.last; ++i) points.push_back({disc.cx + i * spacing, row.y});
    }
    return points;
}

std::uint64_t particle_count(const Scene& scene) {
    const auto& sources = scene.particles;
    const double h = scene.params.h;
    const double spacing = sources.spacing > 0 ? sources.spacing : h;
    std::uint64_t count = sources.points.size();
    for (const auto& block : sources.blocks) {
        const BlockAxes axes = block_axes(block, spacing, h, scene.box);
        count += static_cast<std::uint64_t>(axes.columns) * static_cast<std::uint64_t>(axes.rows);
    }
    for (const auto& disc : sources.discs) {
        const long reach = disc_reach(disc, spacing);
        for (long j = -reach; j <= reach; ++j) {
            const DiscRow row = disc_row(disc, spacing, h, scene.box, j, reach);
            if (row.first <= row.last) count += static_cast<std::uint64_t>(row.last - row.first + 1);
        }
    }
    return count;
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
        const auto more = grid_block(block, spacing, h, scene.box);
        points.insert(points.end(), more.begin(), more.end());
    }
    for (const auto& disc : sources.discs) {
        const auto more = grid_disc(disc, spacing, h, scene.box);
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
