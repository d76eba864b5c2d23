// The consistent model's studies of docs/accuracy.md: its resting tank on walls of dummy particles
// and its energy without dissipation.

#include <cmath>

#include "sph/study/accuracy_parts.hpp"

namespace sph::study {

// The resting tank in the consistent model: 0.3 m wide and 0.2 m deep on walls of dummy particles,
// water's viscosity and alpha = 0.1, in fixed steps of 0.15 of the acoustic limit; the profile's
// error as the coursework tank's, at 1, 2 and 3 s, and over the last second: the pressures of
// samples every 0.01 s averaged layer by layer, which averages out the acoustic breathing that the
// start from a uniform density sets off and the artificial viscosity damps only slowly. At the
// default 1.3 spacings per smoothing length and at 2: the wider kernel's sums are more exact on
// particles that left their lattice, and it costs about (2 / 1.3)^2 times more per step.
void consistent_tank(const std::vector<double>& resolutions, double ratio, AccuracyFindings& findings,
                     std::vector<Row>& rows) {
    constexpr auto times = ConsistentTankFindings::times;
    for (const double h : resolutions) {
        const Scene scene = load_scene("dam-break", {"--model", "consistent", "--walls", "dummy-particles", "--box",
                                                     "0 0.3 0 0.5", "--block", "0 0.3 0 0.2", "--h", number(h, 17),
                                                     "--noise", "0", "--mu", "0.001", "--alpha", "0.1", "--dt",
                                                     number(1e-4 * h / 0.01, 17), "--T", number(times.back(), 17),
                                                     "--smoothing-ratio", number(ratio, 17)});
        ConsistentTankFindings tank{h, ratio};
        tank.error.fill(NAN);
        Layers last_second;
        double tops = 0, samples = 0, next_sample = times.back() - 1.0;
        const auto sample = [&](const Simulation& s) {
            for (std::size_t k = 0; k < times.size(); ++k) {
                if (std::abs(s.time() - times[k]) > 1e-9) continue;
                tank.error[k] = tank_profile(s.gather(), h, scene.params.rho0, scene.params.g)[0];
            }
            if (s.time() >= next_sample - 1e-9) {
                tops += add_to_layers(s.gather(), h, last_second);
                samples += 1;
                next_sample += 0.01;
            }
        };
        Point p{"resolution: consistent tank", "tank, consistent model, smoothing ratio " + number(ratio, 3),
                scheme_names[0], "fixed", h, {}, NAN};
        p.result = run_scene(scene, sample);
        tank.stable = p.result.stable;
        tank.particles = p.result.final_state.size();
        if (tank.stable) {
            tank.averaged_error =
                profile_error(last_second, tops / samples + h / 2, h, scene.params.rho0, scene.params.g)[0];
            p.error = tank.averaged_error;
        }
        Row row = {number(ratio, 3), number(h, 3), std::to_string(tank.particles)};
        for (const double error : tank.error) row.push_back(number(error, 3));
        row.push_back(number(p.error, 3));
        end_row(std::move(row), p, rows);
        findings.consistent_tanks.push_back(tank);
        findings.points.push_back(std::move(p));
    }
}

void consistent_energy(const std::vector<double>& steps, AccuracyFindings& findings, std::vector<Row>& rows) {
    for (const double dt : steps) {
        InviscidEnergy energy = inviscid_energy_error(dt);
        Point p{"energy: consistent model", "droplet, inviscid, consistent model", scheme_names[0], "fixed", dt, {}, NAN};
        p.result = std::move(energy.result);
        p.error = energy.largest_error;
        log_point(p);
        findings.consistent_energy.push_back({dt, p.error, energy.initial});
        rows.push_back({number(dt, 4), std::to_string(p.result.steps), number(p.error, 3),
                        number(p.error / energy.initial, 3), number(p.result.wall_seconds, 3)});
        findings.points.push_back(std::move(p));
    }
}

}  // namespace sph::study
