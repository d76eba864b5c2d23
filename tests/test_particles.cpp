// The particles' reorderings against their definition: field[k] becomes the old field[order[k]]
// for the fields that travel, the others only take the new size; and `before` keeps the old.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "sph/data/particles.hpp"

namespace sph {
namespace {

Particles numbered_particles(std::size_t n) {
    // Every value of every field different, so that a field read from the wrong place shows.
    Particles p;
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double base = 100.0 * static_cast<double>(i);
        p.x[i] = base + 1, p.y[i] = base + 2, p.vx[i] = base + 3, p.vy[i] = base + 4;
        p.rho[i] = base + 5, p.p[i] = base + 6, p.ax[i] = base + 7, p.ay[i] = base + 8, p.rho_offset[i] = base + 9;
        p.id[i] = static_cast<std::int64_t>(1000 + i);
    }
    return p;
}

// The fields of `moved` against those of `old`, read through `order` where they travel.
void expect_reordered(const Particles& moved, const Particles& old, const std::vector<std::uint32_t>& order,
                      Carried carried) {
    const std::size_t n = order.size();
    ASSERT_EQ(moved.id.size(), n);
    const auto expect_field = [&](const std::vector<double>& field, const std::vector<double>& was, bool travels,
                                  const char* name) {
        ASSERT_EQ(field.size(), n) << name;
        if (!travels) return;
        for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(field[k], was[order[k]]) << name << " at " << k;
    };
    expect_field(moved.x, old.x, true, "x");
    expect_field(moved.y, old.y, true, "y");
    expect_field(moved.vx, old.vx, true, "vx");
    expect_field(moved.vy, old.vy, true, "vy");
    expect_field(moved.rho, old.rho, carried.density_and_pressure, "rho");
    expect_field(moved.p, old.p, carried.density_and_pressure, "p");
    expect_field(moved.ax, old.ax, carried.accelerations, "ax");
    expect_field(moved.ay, old.ay, carried.accelerations, "ay");
    expect_field(moved.rho_offset, old.rho_offset, carried.density_offset, "rho_offset");
    for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(moved.id[k], old.id[order[k]]) << "id at " << k;
}

TEST(Particles, APermutationMovesTheFieldsThatTravelAndKeepingOneKeepsTheOldState) {
    std::mt19937 random(5);
    for (const std::size_t n : {0u, 1u, 2u, 7u, 4096u, 10001u}) {
        std::vector<std::uint32_t> order(n);
        std::iota(order.begin(), order.end(), 0u);
        std::shuffle(order.begin(), order.end(), random);
        for (const Carried carried : {Carried{false, false, false}, Carried{true, false, false},
                                      Carried{false, true, true}, Carried{true, true, true}}) {
            for (const std::size_t threads : {1u, 3u}) {
                const Threading threading{.threads = threads, .minimum_share = 64};
                const Particles old = numbered_particles(n);
                Particles permuted = old;
                std::vector<double> scratch;
                std::vector<std::int64_t> id_scratch;
                permuted.permute(order, scratch, id_scratch, carried, threading);
                expect_reordered(permuted, old, order, carried);

                Particles kept_in_place = old, before;
                kept_in_place.permute_keeping(order, before, carried, threading);
                expect_reordered(kept_in_place, old, order, carried);
                // `before` holds the state and the carried fields in their old order.
                EXPECT_EQ(before.x, old.x);
                EXPECT_EQ(before.y, old.y);
                EXPECT_EQ(before.vx, old.vx);
                EXPECT_EQ(before.vy, old.vy);
                EXPECT_EQ(before.id, old.id);
                if (carried.accelerations) {
                    EXPECT_EQ(before.ax, old.ax);
                }
                if (carried.density_and_pressure) {
                    EXPECT_EQ(before.p, old.p);
                }
            }
        }
    }
}

}  // namespace
}  // namespace sph
