// Particle placement against model.md: counts and coordinates of the coursework scenes, grid
// refinement with h, and noise that depends only on (seed, id, coordinate).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sph/io/run_config.hpp"
#include "sph/model/initial_conditions.hpp"

namespace sph {
namespace {

std::vector<Point> positions_of(const std::vector<std::string>& args) {
    return initial_positions(load_run_config(args).scene);
}

TEST(InitialConditions, CourseworkScenesHaveTheirParticleCounts) {
    const std::map<std::string, std::size_t> counts = {
        {"one-particle", 1}, {"two-particles", 2}, {"three-particles", 3}, {"four-particles", 4},
        {"dam-break", 400},  {"block-drop", 651},  {"droplet", 317},
    };
    for (const auto& [name, count] : counts) {
        EXPECT_EQ(positions_of({"--case", name}).size(), count) << name;
        EXPECT_EQ(positions_of({"--ic-" + name}).size(), count) << name;
    }
}

TEST(InitialConditions, DamBreakGridIsRowByRowFromTheWall) {
    const auto points = positions_of({"--case", "dam-break", "--noise", "0"});
    ASSERT_EQ(points.size(), 400u);
    for (std::size_t id = 0; id < points.size(); ++id) {
        EXPECT_NEAR(points[id][0], 0.01 * static_cast<double>(id % 20 + 1), 1e-15);
        EXPECT_NEAR(points[id][1], 0.01 * static_cast<double>(id / 20 + 1), 1e-15);
    }
}

TEST(InitialConditions, RefiningHRefinesTheGrid) {
    EXPECT_EQ(positions_of({"--case", "dam-break", "--h", "0.005"}).size(), 1600u);
    EXPECT_EQ(positions_of({"--case", "dam-break", "--h", "0.000625"}).size(), 320u * 320u);
}

TEST(InitialConditions, ExplicitPointsMayNameH) {
    const auto points = positions_of({"--case", "two-particles", "--h", "0.02"});
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[1][1], 0.02);
}

TEST(InitialConditions, DiscIsSymmetricAndCentred) {
    const auto points = grid_disc({0.5, 0.7, 0.1}, 0.01, 0.01);
    ASSERT_EQ(points.size(), 317u);
    double sx = 0, sy = 0;
    for (const auto& p : points) {
        sx += p[0] - 0.5;
        sy += p[1] - 0.7;
        EXPECT_LE(std::hypot(p[0] - 0.5, p[1] - 0.7), 0.1 + 1e-9);
    }
    EXPECT_NEAR(sx, 0.0, 1e-12);
    EXPECT_NEAR(sy, 0.0, 1e-12);
    // Row by row: y outer, x inner, both increasing.
    for (std::size_t i = 1; i < points.size(); ++i) {
        EXPECT_TRUE(points[i][1] > points[i - 1][1] + 1e-12 ||
                    (std::abs(points[i][1] - points[i - 1][1]) < 1e-12 && points[i][0] > points[i - 1][0]));
    }
}

TEST(InitialConditions, ADiscPastTheWallsKeepsItsPartInsideAsBlocksDo) {
    // A disc of radius 0.7 in the unit box: without clipping 1256 of its 3853 points would lie
    // outside the walls. Against a brute-force filter of every lattice point of the disc.
    const GridDisc disc{0.5, 0.5, 0.7};
    const double spacing = 0.02, h = 0.01;
    const auto points = grid_disc(disc, spacing, h);
    std::size_t inside = 0, whole = 0, beyond_walls = 0;
    for (long j = -40; j <= 40; ++j) {
        for (long i = -40; i <= 40; ++i) {
            if (std::hypot(i * spacing, j * spacing) > disc.r + 1e-9 * spacing) continue;
            ++whole;
            const double x = disc.cx + i * spacing, y = disc.cy + j * spacing;
            inside += x >= h - 1e-11 && x <= 1 - h + 1e-11 && y >= h - 1e-11 && y <= 1 - h + 1e-11;
            beyond_walls += x < 0 || x > 1 || y < 0 || y > 1;
        }
    }
    EXPECT_EQ(whole, 3853u);
    EXPECT_EQ(points.size(), inside);
    EXPECT_EQ(beyond_walls, 1256u);
    for (const auto& p : points) {
        EXPECT_GE(std::min(p[0], p[1]), h - 1e-11);
        EXPECT_LE(std::max(p[0], p[1]), 1 - h + 1e-11);
    }
    // The count that validation makes without making them agrees.
    const Scene scene = load_run_config({"--case", "droplet", "--disc", "0.5", "0.5", "0.7", "--spacing", "0.02"}).scene;
    EXPECT_EQ(particle_count(scene), initial_positions(scene).size());
}

TEST(InitialConditions, NoiseIsBoundedCentredAndKeyedOnlyByItsCounter) {
    const auto clean = positions_of({"--case", "block-drop", "--noise", "0"});
    const auto noisy = positions_of({"--case", "block-drop"});  // noise = 0.05 of h
    ASSERT_EQ(clean.size(), noisy.size());
    double mean = 0.0, largest = 0.0;
    for (std::size_t id = 0; id < clean.size(); ++id) {
        for (int c = 0; c < 2; ++c) {
            const double offset = noisy[id][c] - clean[id][c];
            EXPECT_LE(std::abs(offset), 0.05 * 0.01 + 1e-15);
            EXPECT_NEAR(offset, 0.05 * 0.01 * counter_uniform(1, id, c), 1e-16);  // x + a - x rounds
            mean += offset;
            largest = std::max(largest, std::abs(offset));
        }
    }
    EXPECT_LT(std::abs(mean) / (2.0 * clean.size()), 5e-5);
    EXPECT_GT(largest, 0.04 * 0.01);
    // A pure function of its key: the same value whenever and in whatever order it is asked.
    EXPECT_EQ(counter_uniform(3, 17, 1), counter_uniform(3, 17, 1));
    EXPECT_NE(counter_uniform(3, 17, 1), counter_uniform(3, 17, 0));
    EXPECT_NE(counter_uniform(3, 17, 1), counter_uniform(4, 17, 1));
    EXPECT_NE(counter_uniform(3, 17, 1), counter_uniform(3, 18, 1));
}

TEST(InitialConditions, CounterUniformIsUniform) {
    // Ten bins over [-1, 1): a chi-squared test at 100,000 draws (critical value 27.9 at p = 0.001).
    std::vector<int> bins(10, 0);
    const int draws = 100000;
    for (int id = 0; id < draws; ++id) {
        const double u = counter_uniform(42, static_cast<std::uint64_t>(id), id % 2);
        ASSERT_GE(u, -1.0);
        ASSERT_LT(u, 1.0);
        ++bins[static_cast<std::size_t>((u + 1.0) * 5.0)];
    }
    double chi2 = 0.0;
    for (const int count : bins) chi2 += std::pow(count - draws / 10.0, 2) / (draws / 10.0);
    EXPECT_LT(chi2, 27.9);
}

}  // namespace
}  // namespace sph
