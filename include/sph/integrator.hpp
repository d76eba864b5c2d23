#pragma once
// Leap-frog time integration and the walls (model.md steps 7 and 8).

#include "sph/particles.hpp"
#include "sph/scene.hpp"

namespace sph {

/// v <- v + a dt [dt in s]. The first step passes dt / 2 so that velocities live at half steps.
void kick(Particles& particles, double dt);

/// x <- x + v dt [dt in s].
void drift(Particles& particles, double dt);

/// The walls of the box [0, 1]^2 at distance h [m], for each axis on its own, tangential velocity
/// untouched. Strict inequalities: a particle exactly at h is not reflected.
struct Walls {
    WallMode mode;
    double h;  ///< [m]
    double e;  ///< coefficient of restitution

    /// Before the position update: the `approach` variant reverses and damps the normal velocity of
    /// a particle within h of a wall and moving towards it.
    void before_drift(Particles& particles) const;
    /// After the position update: `clamp` puts a particle beyond h back on the wall line and
    /// multiplies its normal velocity by -e.
    void after_drift(Particles& particles) const;
};

}  // namespace sph
