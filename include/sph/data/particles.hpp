#pragma once
// Particle state as one array per field (structure of arrays), so the neighbour loops stream
// through memory. The order of the arrays is the cell order of the last binning; the global id is
// the identity that outputs and tests match on.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "sph/data/thread_shares.hpp"

namespace sph {

/// What a reordering carries besides the state (position, velocity, id): the derived fields where
/// they are read before a pass computes them again. Left out, they keep the new size, not values.
struct Carried {
    bool density_and_pressure = true;
    bool accelerations = true;
    /// Only a run of continuity density has the field (Particles::rho_offset) to carry.
    bool density_offset = false;
};

/// The smallest and largest coordinates of a set of particles [m]; lowest above highest when the
/// set is empty, as one made by default is.
struct ParticleExtent {
    double lowest_x = std::numeric_limits<double>::infinity(), highest_x = -std::numeric_limits<double>::infinity();
    double lowest_y = std::numeric_limits<double>::infinity(), highest_y = -std::numeric_limits<double>::infinity();
    void include(double x, double y) {
        lowest_x = std::min(lowest_x, x);
        highest_x = std::max(highest_x, x);
        lowest_y = std::min(lowest_y, y);
        highest_y = std::max(highest_y, y);
    }
    void include(const ParticleExtent& other) {
        include(other.lowest_x, other.lowest_y);
        include(other.highest_x, other.highest_y);
    }
};

struct Particles {
    std::vector<double> x, y;    ///< position [m]
    std::vector<double> vx, vy;  ///< velocity [m/s] (at half steps once the run has started)
    std::vector<double> rho;     ///< density [kg/m^3]
    std::vector<double> p;       ///< pressure [Pa]
    std::vector<double> ax, ay;  ///< acceleration [m/s^2]
    /// Continuity density (DensityMode::continuity): rho minus the kernel sum [kg/m^3], the part
    /// of the density the particle carries (fluid_model.hpp); 0 otherwise.
    std::vector<double> rho_offset;
    std::vector<std::int64_t> id;

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n);
    /// Removes the particles where `gone` is 1, keeping the order of the others.
    void remove(const std::vector<std::uint8_t>& gone);

    /// Reorders every field so that new position k holds what was at position order[k].
    /// The scratch vectors are reused between calls, so that binning allocates nothing each step.
    /// `threading` may share each field among threads (thread_shares.hpp).
    void permute(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                 std::vector<std::int64_t>& id_scratch, Carried carried = {}, const Threading& threading = {});
    /// As permute, with `before`'s arrays in place of the scratch buffers, one for each field:
    /// afterwards `before` holds the state and the carried fields as they were, in their old
    /// order, which a run keeps as the state its step started from without copying it (its
    /// other fields are not touched).
    void permute_keeping(const std::vector<std::uint32_t>& order, Particles& before, Carried carried = {},
                         const Threading& threading = {});
    /// Swaps the state (positions, velocities, ids) and the fields `carried` names with other's.
    void swap_fields(Particles& other, Carried carried);
};

}  // namespace sph
