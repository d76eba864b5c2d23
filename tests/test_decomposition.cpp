// The decomposition into blocks of cells, against brute force over the cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "sph/parallel/decomposition.hpp"

namespace sph {
namespace {

// Random cuts with some coinciding (empty strips and blocks), against brute force over the cells.
TEST(Blocks, OwnersHaloRanksAndNeighboursAreThoseOfTheCellsAroundEachBlock) {
    std::mt19937 random(3);
    const auto random_cuts = [&](int parts, int length) {
        std::vector<int> cuts(parts + 1);
        for (int& cut : cuts) cut = static_cast<int>(random() % (length + 1));
        std::sort(cuts.begin(), cuts.end());
        cuts.front() = 0;
        cuts.back() = length;
        return cuts;
    };
    for (int trial = 0; trial < 300; ++trial) {
        const int strips = 1 + static_cast<int>(random() % 5), per_strip = 1 + static_cast<int>(random() % 4);
        const int columns = 1 + static_cast<int>(random() % 12), rows = 1 + static_cast<int>(random() % 12);
        const int ranks = strips * per_strip;
        BlockDecomposition blocks(ranks, columns, rows);
        std::vector<std::vector<int>> row_cuts;
        for (int s = 0; s < strips; ++s) row_cuts.push_back(random_cuts(per_strip, rows));
        const auto column_cuts = random_cuts(strips, columns);
        blocks.set_cuts(column_cuts, row_cuts);
        // The owner of each cell, straight from the cuts.
        std::vector<int> owner(columns * rows, -1);
        for (int s = 0; s < strips; ++s) {
            for (int b = 0; b < per_strip; ++b) {
                for (int c = column_cuts[s]; c < column_cuts[s + 1]; ++c) {
                    for (int r = row_cuts[s][b]; r < row_cuts[s][b + 1]; ++r) owner[r * columns + c] = s * per_strip + b;
                }
            }
        }
        const auto owners_within = [&](int rank, int distance) {  // of cells within `distance` of rank's cells
            std::vector<int> found;
            for (int r = 0; r < rows; ++r) {
                for (int c = 0; c < columns; ++c) {
                    if (owner[r * columns + c] != rank) continue;
                    for (int dr = -distance; dr <= distance; ++dr) {
                        for (int dc = -distance; dc <= distance; ++dc) {
                            const int rr = r + dr, cc = c + dc;
                            if (rr < 0 || rr >= rows || cc < 0 || cc >= columns) continue;
                            if (owner[rr * columns + cc] != rank) found.push_back(owner[rr * columns + cc]);
                        }
                    }
                }
            }
            std::sort(found.begin(), found.end());
            found.erase(std::unique(found.begin(), found.end()), found.end());
            return found;
        };
        for (int r = 0; r < rows; ++r) {
            for (int c = 0; c < columns; ++c) {
                ASSERT_EQ(blocks.owner(c, r), owner[r * columns + c]) << "trial " << trial;
                const RankSet halo = blocks.halo_ranks(c, r);
                std::vector<int> got(halo.begin(), halo.end());
                std::sort(got.begin(), got.end());
                std::vector<int> expected;
                for (int dr = -1; dr <= 1; ++dr) {
                    for (int dc = -1; dc <= 1; ++dc) {
                        const int rr = r + dr, cc = c + dc;
                        if (rr < 0 || rr >= rows || cc < 0 || cc >= columns) continue;
                        if (owner[rr * columns + cc] != owner[r * columns + c]) expected.push_back(owner[rr * columns + cc]);
                    }
                }
                std::sort(expected.begin(), expected.end());
                expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
                EXPECT_EQ(got, expected) << "cell " << c << ", " << r << " of trial " << trial;
            }
        }
        for (int rank = 0; rank < ranks; ++rank) {
            EXPECT_EQ(blocks.neighbours(rank), owners_within(rank, 2)) << "rank " << rank << " of trial " << trial;
            for (const int other : blocks.neighbours(rank)) {
                const auto& back = blocks.neighbours(other);
                EXPECT_NE(std::find(back.begin(), back.end(), rank), back.end()) << "not symmetric";
            }
        }
    }
}

}  // namespace
}  // namespace sph
