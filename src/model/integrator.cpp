#include "sph/model/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "sph/data/thread_shares.hpp"
#include "sph/model/consistent_model.hpp"
#include "sph/model/lanes.hpp"

namespace sph {

namespace {

// x <- x + v dt over one share, through restricted pointers: the loop then holds dt in a register
// and is vectorised, where stores through the vectors could alias the captured dt.
void advance(double* __restrict x, const double* __restrict v, double dt, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) x[i] += v[i] * dt;
}

}  // namespace

void kick(Particles& particles, double dt, const Threading& threading) {
    for_shares_of(particles.size(), threading, [&particles, dt](std::size_t begin, std::size_t end) {
        advance(particles.vx.data(), particles.ax.data(), dt, begin, end);
        advance(particles.vy.data(), particles.ay.data(), dt, begin, end);
    });
}

void drift(Particles& particles, double dt, const Threading& threading) {
    for_shares_of(particles.size(), threading, [&particles, dt](std::size_t begin, std::size_t end) {
        advance(particles.x.data(), particles.vx.data(), dt, begin, end);
        advance(particles.y.data(), particles.vy.data(), dt, begin, end);
    });
}

namespace {

struct IndexSpan {
    std::size_t begin, end;
};

// The walls act on each particle alone: on shares of the particles, each share summing the energy
// it removes on its own. The sums are exact, so merging them gives the bits of one sum in any
// order, on any number of threads.
template <typename Body>
void on_shares(std::size_t n, const Threading& threading, ExactSum& removed, const Body& body) {
    const EvenShares shares(n, threading);
    if (shares.count == 1) {
        body(IndexSpan{0, n}, removed);
        return;
    }
    std::vector<ExactSum> parts(shares.count);
    run_shares(shares.count, [&](std::size_t s) { body(IndexSpan{shares.begin(s), shares.end(s)}, parts[s]); });
    for (const ExactSum& part : parts) removed.merge(part);
}

// The hits are rare: the particles are looked at a block at a time, by comparisons without
// branches (two at once, lanes.hpp), and only a block with a hit is visited again, particle by
// particle. The particles below low or above high, in slot order, get `hit(i)`; a NaN is left
// as it is.
template <typename Hit>
void for_each_outside(const double* position, double low, double high, IndexSpan span, const Hit& hit) {
    constexpr std::size_t block = 8;
    std::size_t i = span.begin;
    for (; i + block <= span.end; i += block) {
        LaneMask outside{};
        for (std::size_t k = 0; k < block; k += lane_count) {
            const Lanes x = load_lanes(position + i + k);
            outside |= ~(x >= low) | ~(x <= high);
        }
        if (outside[0] == 0 && outside[1] == 0) continue;
        for (std::size_t k = i; k < i + block; ++k) {
            if (position[k] < low || position[k] > high) hit(k);
        }
    }
    for (; i < span.end; ++i) {
        if (position[i] < low || position[i] > high) hit(i);
    }
}

void clamp_axis(std::vector<double>& position, std::vector<double>& velocity, double low, double high, double e,
                const std::uint8_t* counted, IndexSpan span, ExactSum& removed) {
    for_each_outside(position.data(), low, high, span, [&](std::size_t i) {
        const double x = position[i];
        const double u = velocity[i];
        position[i] = x < low ? low : high;
        velocity[i] = -e * u;
        if (!counted || counted[i]) removed.add((1.0 - e * e) * u * u);
    });
}

// One bounce in the frame where the wall line is at 0 and the fluid side positive: `depth` is
// how far beyond the line the drift ended (> 0), `v` the half-step velocity and `a` the step's
// acceleration, both towards the fluid side. Returns the distance from the line at the step's
// end and sets v to the new half-step velocity; `impact` gets the speed at the wall.
double bounce(double depth, double& v, double a, double e, double dt, double& impact) {
    const double v_start = v - 0.5 * a * dt;  // the velocity at the start of the step
    const double start = -depth - v * dt;     // the distance from the line then
    // start + v_start s + a s^2 / 2 = 0, the first root in (0, dt], in the form that keeps its
    // precision when a is small.
    double s = -1.0;
    const double discriminant = v_start * v_start - 2.0 * a * start;
    if (start >= 0 && discriminant >= 0) {
        if (v_start < 0) {
            s = start / (0.5 * (std::sqrt(discriminant) - v_start));
        } else if (a < 0) {  // moving away at the start, pulled back across by the acceleration
            s = -(v_start + std::sqrt(discriminant)) / a;
        }
    }
    if (!(s >= 0 && s <= dt)) {
        // Started beyond the line or met it in no way the quadratic sees: mirror and damp.
        impact = std::abs(v);
        v = -e * v;
        return std::min(e * depth, 1.0);
    }
    const double v_wall = v_start + a * s;
    impact = std::abs(v_wall);
    const double u = -e * v_wall, rest = dt - s;
    v = u + a * rest - 0.5 * a * dt;
    return std::max(u * rest + 0.5 * a * rest * rest, 0.0);
}

void reflect_axis(std::vector<double>& position, std::vector<double>& velocity, const std::vector<double>& acceleration,
                  double low, double high, double e, double dt, const std::uint8_t* counted, IndexSpan span,
                  ExactSum& removed) {
    for_each_outside(position.data(), low, high, span, [&](std::size_t i) {
        const double x = position[i];
        double impact = 0.0;
        if (x < low) {
            position[i] = std::min(low + bounce(low - x, velocity[i], acceleration[i], e, dt, impact), high);
        } else {
            double v = -velocity[i];
            position[i] = std::max(high - bounce(x - high, v, -acceleration[i], e, dt, impact), low);
            velocity[i] = -v;
        }
        if (!counted || counted[i]) removed.add((1.0 - e * e) * impact * impact);
    });
}

void reflect_approaching_axis(const std::vector<double>& position, std::vector<double>& velocity, double low,
                              double high, double e, const std::uint8_t* counted, IndexSpan span, ExactSum& removed) {
    for (std::size_t i = span.begin; i < span.end; ++i) {
        const double u = velocity[i];
        if ((position[i] < low && u < 0.0) || (position[i] > high && u > 0.0)) {
            velocity[i] = -e * u;
            if (!counted || counted[i]) removed.add((1.0 - e * e) * u * u);
        }
    }
}

}  // namespace

Walls walls_of(const Scene& scene) {
    const bool dummy = scene.walls == WallMode::dummy_particles;
    return {dummy ? WallMode::clamp : scene.walls, scene.box, dummy ? 0.5 * particle_spacing(scene) : scene.params.h,
            scene.params.e, scene.stepping.scheme == Scheme::second_order};
}

void Walls::before_drift(Particles& particles, ExactSum& removed, const std::vector<std::uint8_t>* counted,
                         const Threading& threading) const {
    if (mode != WallMode::approach) return;
    const std::uint8_t* mask = counted ? counted->data() : nullptr;
    on_shares(particles.size(), threading, removed, [&](IndexSpan span, ExactSum& sum) {
        reflect_approaching_axis(particles.x, particles.vx, box.x0 + h, box.x1 - h, e, mask, span, sum);
        reflect_approaching_axis(particles.y, particles.vy, box.y0 + h, box.y1 - h, e, mask, span, sum);
    });
}

void Walls::after_drift(Particles& particles, double dt, ExactSum& removed, const std::vector<std::uint8_t>* counted,
                        const Threading& threading) const {
    if (mode != WallMode::clamp) return;
    const std::uint8_t* mask = counted ? counted->data() : nullptr;
    on_shares(particles.size(), threading, removed, [&](IndexSpan span, ExactSum& sum) {
        if (reflect_at_crossing) {
            reflect_axis(particles.x, particles.vx, particles.ax, box.x0 + h, box.x1 - h, e, dt, mask, span, sum);
            reflect_axis(particles.y, particles.vy, particles.ay, box.y0 + h, box.y1 - h, e, dt, mask, span, sum);
            return;
        }
        clamp_axis(particles.x, particles.vx, box.x0 + h, box.x1 - h, e, mask, span, sum);
        clamp_axis(particles.y, particles.vy, box.y0 + h, box.y1 - h, e, mask, span, sum);
    });
}

}  // namespace sph
