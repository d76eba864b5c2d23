#include "sph/model/boundary_particles.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

BoundaryParticles::BoundaryParticles(const Domain& box, double spacing, double support, bool no_slip)
    : no_slip_(no_slip), layers_(static_cast<int>(std::ceil(support / spacing - 1e-9))) {
    // Points of the lattice on a side: the side's start plus whole spacings, to its end (a hair
    // of tolerance, as the fluid's grid has).
    const double tolerance = 1e-9 * spacing;
    const double overhang = (layers_ - 1) * spacing;
    const auto add_points = [&](Side side, double from, double to, bool inclusive, auto position) {
        for (long i = 0;; ++i) {
            const double along = from + static_cast<double>(i) * spacing;
            if (inclusive ? along > to + tolerance : along >= to - tolerance) break;
            for (int layer = 0; layer < layers_; ++layer) {
                const auto [x, y] = position(along, layer * spacing);
                side.index.push_back(static_cast<std::uint32_t>(x_.size()));
                side.along.push_back(along);
                x_.push_back(x);
                y_.push_back(y);
            }
        }
        sides_.push_back(std::move(side));
    };
    // The bottom and top walls span the corners; the left and right walls lie between them.
    add_points({{}, {}, true, box.y0, true}, box.x0 - overhang, box.x1 + overhang, true,
               [&](double along, double depth) { return std::pair{along, box.y0 - depth}; });
    add_points({{}, {}, true, box.y1, false}, box.x0 - overhang, box.x1 + overhang, true,
               [&](double along, double depth) { return std::pair{along, box.y1 + depth}; });
    add_points({{}, {}, false, box.x0, true}, box.y0 + spacing, box.y1, false,
               [&](double along, double depth) { return std::pair{box.x0 - depth, along}; });
    add_points({{}, {}, false, box.x1, false}, box.y0 + spacing, box.y1, false,
               [&](double along, double depth) { return std::pair{box.x1 + depth, along}; });
    const std::size_t n = x_.size();
    sums_.assign(sum_width * n, 0.0);
    for (auto* field : {&vx_, &vy_, &p_, &rho_, &volume_, &pressure_term_}) field->assign(n, 0.0);
}

void BoundaryParticles::add_to_densities(Particles& fluid, const WendlandKernel& kernel, double mass) {
    const std::size_t n = fluid.size();
    pairs_.first.resize(n + 1);
    pairs_.partner.clear();
    const double reach = kernel.h, reach2 = kernel.h2;
    const double scale = mass * kernel.density_coefficient;
    for (std::size_t i = 0; i < n; ++i) {
        pairs_.first[i] = pairs_.partner.size();
        const double xi = fluid.x[i], yi = fluid.y[i];
        double sum = 0.0;
        for (const Side& side : sides_) {
            // Every layer lies on the side's line or beyond it, away from the fluid.
            const double across = side.horizontal ? yi : xi;
            if ((side.low ? across - side.line : side.line - across) >= reach) continue;
            const double centre = side.horizontal ? xi : yi;
            const auto begin = std::lower_bound(side.along.begin(), side.along.end(), centre - reach);
            const auto end = std::upper_bound(begin, side.along.end(), centre + reach);
            for (auto k = begin; k != end; ++k) {
                const std::uint32_t w = side.index[static_cast<std::size_t>(k - side.along.begin())];
                const double dx = xi - x_[w], dy = yi - y_[w];
                const double r2 = dx * dx + dy * dy;
                if (!(r2 < reach2)) continue;
                pairs_.partner.push_back(w);
                sum += kernel.density_shape(r2);
            }
        }
        if (pairs_.partner.size() > pairs_.first[i]) fluid.rho[i] += scale * sum;
    }
    pairs_.first[n] = pairs_.partner.size();
}

void BoundaryParticles::sum_fluid(const Particles& fluid, const double* vx, const double* vy,
                                  const WendlandKernel& kernel, double g) {
    std::fill(sums_.begin(), sums_.end(), 0.0);
    // Scattered from the fluid in its slot order, the global (cell, id) order on any rank: the
    // same sums in the same order on any threads, and on the rank that owns the wall's cell.
    for (std::size_t i = 0; i + 1 < pairs_.first.size(); ++i) {
        for (std::size_t k = pairs_.first[i]; k < pairs_.first[i + 1]; ++k) {
            const std::uint32_t w = pairs_.partner[k];
            const double dx = x_[w] - fluid.x[i], dy = y_[w] - fluid.y[i];
            // The kernel's constant cancels in the ratios.
            const double weight = kernel.density_shape(dx * dx + dy * dy);
            double* sum = &sums_[sum_width * w];
            sum[0] += weight;
            // (g - a_w) . r_wf rho_f with g = (0, -g) and walls at rest.
            sum[1] += (fluid.p[i] - g * dy * fluid.rho[i]) * weight;
            sum[2] += vx[i] * weight;
            sum[3] += vy[i] * weight;
        }
    }
}

void BoundaryParticles::set_fields(const TaitEquation& equation, double mass) {
    for (std::size_t w = 0; w < x_.size(); ++w) {
        const double* sum = &sums_[sum_width * w];
        const double weight = sum[0];
        const bool wetted = weight > 0.0;
        // Held at 0 from below as the fluid's equation holds its pressures.
        p_[w] = wetted ? std::max(sum[1] / weight, 0.0) : 0.0;
        rho_[w] = equation.density(p_[w]);
        // No-slip: the velocity that makes the mean of the wall's and the fluid's vanish at the wall.
        vx_[w] = no_slip_ && wetted ? -sum[2] / weight : 0.0;
        vy_[w] = no_slip_ && wetted ? -sum[3] / weight : 0.0;
        // Free slip: a zero volume removes the walls from the laminar viscosity, which reads it.
        volume_[w] = no_slip_ ? mass / rho_[w] : 0.0;
        pressure_term_[w] = mass * p_[w] / (rho_[w] * rho_[w]);
    }
}

PairFields BoundaryParticles::fields(double mass) const {
    return {x_.data(), y_.data(), vx_.data(), vy_.data(), p_.data(), rho_.data(), volume_.data(), pressure_term_.data(),
            mass};
}

BoundaryParticles boundary_particles_of(const Scene& scene) {
    return BoundaryParticles(scene.box, particle_spacing(scene), support_radius(scene),
                             scene.consistent.wall_slip == WallSlip::no_slip);
}

}  // namespace sph
