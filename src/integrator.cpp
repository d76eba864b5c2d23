#include "sph/integrator.hpp"

namespace sph {

void kick(Particles& particles, double dt) {
    const std::size_t n = particles.size();
    for (std::size_t i = 0; i < n; ++i) {
        particles.vx[i] += particles.ax[i] * dt;
        particles.vy[i] += particles.ay[i] * dt;
    }
}

void drift(Particles& particles, double dt) {
    const std::size_t n = particles.size();
    for (std::size_t i = 0; i < n; ++i) {
        particles.x[i] += particles.vx[i] * dt;
        particles.y[i] += particles.vy[i] * dt;
    }
}

namespace {

void clamp_axis(std::vector<double>& position, std::vector<double>& velocity, double low, double high, double e) {
    const std::size_t n = position.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (position[i] < low) {
            position[i] = low;
            velocity[i] = -e * velocity[i];
        } else if (position[i] > high) {
            position[i] = high;
            velocity[i] = -e * velocity[i];
        }
    }
}

void reflect_approaching_axis(const std::vector<double>& position, std::vector<double>& velocity, double low,
                              double high, double e) {
    const std::size_t n = position.size();
    for (std::size_t i = 0; i < n; ++i) {
        if ((position[i] < low && velocity[i] < 0.0) || (position[i] > high && velocity[i] > 0.0)) {
            velocity[i] = -e * velocity[i];
        }
    }
}

}  // namespace

void Walls::before_drift(Particles& particles) const {
    if (mode != WallMode::approach) return;
    reflect_approaching_axis(particles.x, particles.vx, h, 1.0 - h, e);
    reflect_approaching_axis(particles.y, particles.vy, h, 1.0 - h, e);
}

void Walls::after_drift(Particles& particles) const {
    if (mode != WallMode::clamp) return;
    clamp_axis(particles.x, particles.vx, h, 1.0 - h, e);
    clamp_axis(particles.y, particles.vy, h, 1.0 - h, e);
}

}  // namespace sph
