#pragma once
// Leap-frog time integration and the walls (model.md steps 7 and 8).

#include <cstdint>
#include <vector>

#include "sph/data/exact_sum.hpp"
#include "sph/data/particles.hpp"
#include "sph/data/scene.hpp"
#include "sph/data/thread_shares.hpp"

namespace sph {

/// v <- v + a dt [dt in s]. The first step passes dt / 2 so that velocities live at half steps.
/// `threading` may share the particles among threads (thread_shares.hpp).
void kick(Particles& particles, double dt, const Threading& threading = {});

/// x <- x + v dt [dt in s].
void drift(Particles& particles, double dt, const Threading& threading = {});

/// The walls: the lines at distance h [m] inside the box's sides, for each axis on its own,
/// tangential velocity untouched. Strict inequalities: a particle exactly at h is not reflected.
/// Both passes add to `removed`, exactly, (1 - e^2) u^2 for every hit of a particle whose `counted`
/// flag is set (all when null), u its normal velocity: 1/2 m times the total is the kinetic energy
/// the walls took [m^2/s^2], the same on any number of ranks.
/// How far a particle at height y [m] can fall: to the wall line that gravity g [m/s^2] points at
/// (the floor's, or the top's when g < 0).
inline double fall_height(const Domain& box, double h, double g, double y) {
    return g >= 0 ? y - (box.y0 + h) : (box.y1 - h) - y;
}

struct Walls {
    WallMode mode;
    Domain box;
    double h;  ///< [m]
    double e;  ///< coefficient of restitution
    /// Second-order scheme: a particle that crossed the wall line during the step bounces at the
    /// crossing instead of being put on the line (see after_drift).
    bool reflect_at_crossing = false;

    /// Before the position update: the `approach` variant reverses and damps the normal velocity of
    /// a particle within h of a wall and moving towards it.
    void before_drift(Particles& particles, ExactSum& removed, const std::vector<std::uint8_t>* counted = nullptr,
                      const Threading& threading = {}) const;
    /// After the position update of a step of length dt: `clamp` puts a particle beyond h back on
    /// the wall line and multiplies its normal velocity by -e. With reflect_at_crossing, the step
    /// is replayed as the motion under the step's constant acceleration that leap-frog follows:
    /// the particle meets the wall line at the root of the quadratic, leaves it with -e times its
    /// velocity there, and ends the step where that motion puts it, with the half-step velocity
    /// that gives the right velocity at the step's end (second order through the bounce).
    void after_drift(Particles& particles, double dt, ExactSum& removed, const std::vector<std::uint8_t>* counted = nullptr,
                     const Threading& threading = {}) const;
};

/// The scene's walls. Walls of dummy particles (boundary_particles.hpp) act through the pair terms
/// and keep a clamp as a backstop, on their surface half a spacing inside the box: a particle
/// that their pressure did not stop is put back there.
Walls walls_of(const Scene& scene);

}  // namespace sph
