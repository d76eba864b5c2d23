#include "sph/model/consistent_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "sph/model/initial_conditions.hpp"
#include "sph/model/integrator.hpp"

namespace sph {

double resolved_sound_speed(const Scene& scene) {
    if (scene.consistent.c0 > 0) return scene.consistent.c0;
    const double g = scene.terms.has(Term::gravity) ? scene.params.g : 0.0;
    double drop = 0.0;
    for (const Point& point : initial_positions(scene)) {
        drop = std::max(drop, fall_height(scene.box, scene.params.h, g, point[1]));
    }
    const double fall = std::sqrt(2.0 * std::abs(g) * drop);
    const double thrown = std::hypot(scene.particles.velocity[0], scene.particles.velocity[1]);
    return std::max(10.0 * std::max(fall, thrown), 1.0);
}

namespace {

// The sum of term(dx, dy) over every lattice point within the support, the centre included;
// summed from the outside in, so that the small terms are not lost against the large.
template <typename Term>
double lattice_sum(const WendlandKernel& kernel, double spacing, const Term& term) {
    const long reach = static_cast<long>(std::ceil(kernel.h / spacing));
    double sum = 0.0;
    for (long ring = reach; ring >= 0; --ring) {
        for (long i = -ring; i <= ring; ++i) {
            for (long j = -ring; j <= ring; ++j) {
                if (std::max(std::abs(i), std::abs(j)) != ring) continue;
                sum += term(static_cast<double>(i) * spacing, static_cast<double>(j) * spacing);
            }
        }
    }
    return sum;
}

}  // namespace

double lattice_mass(const WendlandKernel& kernel, double spacing, double rho0) {
    return rho0 / (kernel.density_coefficient *
                   lattice_sum(kernel, spacing, [&](double dx, double dy) { return kernel.density_shape(dx * dx + dy * dy); }));
}

double gradient_lattice_mass(const WendlandKernel& kernel, double spacing, double rho0) {
    return rho0 / (kernel.gradient_coefficient * lattice_sum(kernel, spacing, [&](double dx, double dy) {
                       const double r2 = dx * dx + dy * dy;
                       return r2 < kernel.h2 ? WendlandKernel::gradient_shape(std::sqrt(r2) * kernel.inverse_h) * dy * dy
                                             : 0.0;
                   }));
}

double TaitEquation::elastic_energy(double rho) const {
    // With x = rho / rho0, p = B x^7 - (B - p_b), and the integral of p / rho^2 is
    // (B (x^6 - 1) / 6 + (B - p_b) (1 / x - 1)) / rho0. Below the density where p reaches 0 the
    // pressure is held at 0, so the energy stays where it was there.
    const double held = background < stiffness ? std::pow(1.0 - background / stiffness, 1.0 / gamma) : 0.0;
    const double x = std::max(rho * inverse_rho0, held);
    return (stiffness * std::expm1((gamma - 1.0) * std::log(x)) / (gamma - 1.0) +
            (stiffness - background) * (1.0 - x) / x) *
           inverse_rho0;
}

std::vector<double> initial_densities(const Scene& scene, const std::vector<Point>& positions) {
    const double rho0 = scene.params.rho0;
    std::vector<double> densities(positions.size(), rho0);
    const double g = scene.terms.has(Term::gravity) ? scene.params.g : 0.0;
    if (g <= 0) return densities;  // nothing holds a fluid up against gravity towards +y here
    const double spacing = particle_spacing(scene), gap = 1.5 * spacing;
    const double floor = scene.box.y0 + walls_of(scene).h;
    const TaitEquation equation = tait_equation_of(scene);
    // The lattice's columns, each from the bottom up.
    std::map<long, std::vector<std::pair<double, std::size_t>>> columns;
    for (std::size_t id = 0; id < positions.size(); ++id) {
        columns[std::lround((positions[id][0] - scene.box.x0) / spacing)].push_back({positions[id][1], id});
    }
    for (auto& [column, particles] : columns) {
        std::sort(particles.begin(), particles.end());
        if (particles.front().first > floor + gap) continue;
        std::size_t top = 0;
        while (top + 1 < particles.size() && particles[top + 1].first - particles[top].first <= gap) ++top;
        const double surface = particles[top].first + 0.5 * spacing;
        for (std::size_t k = 0; k <= top; ++k) {
            const auto [y, id] = particles[k];
            densities[id] = equation.density(rho0 * g * (surface - y) + equation.background);
        }
    }
    return densities;
}

}  // namespace sph
