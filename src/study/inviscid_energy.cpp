#include <algorithm>
#include <cmath>

#include "sph/study/study.hpp"

namespace sph::study {

InviscidEnergy inviscid_energy_error(double dt) {
    const Scene scene = load_scene("droplet", {"--model", "consistent", "--density", "summation", "--walls", "none",
                                               "--terms", "pressure", "--alpha", "0", "--noise", "0.2", "--c0", "20",
                                               "--T", "0.02", "--dt", number(dt, 17)});
    InviscidEnergy energy;
    double largest = 0.0;
    std::vector<double> vx, vy;
    // After step n the densities are those of x^(n-1), and the mean of the half-step velocities
    // around it gives v^(n-1) to second order: the energy at the whole step before.
    const auto sample = [&](const Simulation& s) {
        const Particles all = s.gather();
        if (s.steps_done() == 0) {
            energy.initial = s.energies().kinetic + s.elastic_energy();
        } else if (s.steps_done() > 1) {
            double kinetic = 0.0;
            for (std::size_t i = 0; i < all.size(); ++i) {
                const double ux = 0.5 * (all.vx[i] + vx[i]), uy = 0.5 * (all.vy[i] + vy[i]);
                kinetic += 0.5 * s.mass() * (ux * ux + uy * uy);
            }
            largest = std::max(largest, std::abs(kinetic + s.elastic_energy() - energy.initial));
        }
        vx = all.vx, vy = all.vy;
    };
    energy.result = run_scene(scene, sample);
    if (energy.result.stable) energy.largest_error = largest;
    return energy;
}

}  // namespace sph::study
