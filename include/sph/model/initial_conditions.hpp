#pragma once
// Initial particle placement (model.md, "Initial conditions"). Ids follow the order of generation:
// explicit points, then grid blocks, then grid discs, each in the order the scene lists them, and
// row by row (y outer, x inner) within a grid.

#include <array>
#include <cstdint>
#include <vector>

#include "sph/data/scene.hpp"

namespace sph {

using Point = std::array<double, 2>;

/// Grid block clipped to the walls, h inside the box's sides: points x0' + i s while <= x1'
/// (tolerance 1e-9 s), likewise in y.
std::vector<Point> grid_block(const GridBlock& block, double spacing, double h, const Domain& box = {});

/// Grid disc: centre + (i s, j s) for all integers i, j with |(i s, j s)| <= r (tolerance 1e-9 s),
/// clipped to the walls as blocks are: only points at least h inside the box's sides.
std::vector<Point> grid_disc(const GridDisc& disc, double spacing, double h, const Domain& box = {});

/// A uniform number in [-1, 1) that depends only on (seed, particle id, coordinate): the noise is
/// the same whatever the number of ranks or the order in which particles are generated.
double counter_uniform(std::uint64_t seed, std::uint64_t id, int coordinate);

/// How many particles initial_positions(scene) makes, counted without making them.
std::uint64_t particle_count(const Scene& scene);

/// Every particle of the scene, in id order, noise applied.
std::vector<Point> initial_positions(const Scene& scene);

}  // namespace sph
