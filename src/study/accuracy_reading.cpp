// The reading of docs/accuracy.md, written from the study's own measurements: each figure in it
// is computed here from the runs, so that a rerun that measures something else says so.

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/study/accuracy_findings.hpp"

namespace sph::study {
namespace {

const Point* find(const std::vector<Point>& points, const std::string& study, const std::string& scheme,
                  const std::string& mode, double resolution) {
    for (const Point& p : points) {
        if (p.study == study && p.scheme == scheme && p.mode == mode && std::abs(p.resolution - resolution) < 1e-12 * resolution)
            return &p;
    }
    return nullptr;
}

std::string error_of(const Point* p) {
    return p && std::isfinite(p->error) ? number(p->error, 2) : "no result (the run did not complete)";
}

const OrderFindings* order_of(const AccuracyFindings& f, const std::string& scene, const std::string& scheme) {
    for (const OrderFindings& o : f.orders) {
        if (o.scene == scene && o.scheme == scheme) return &o;
    }
    return nullptr;
}

// "first order", "second order", or the slope itself when it is neither.
std::string order_words(double order) {
    if (std::abs(order - 1) < 0.25) return "first order";
    if (std::abs(order - 2) < 0.25) return "second order";
    return "of order " + number(order, 2);
}

std::string range(double lo, double hi, int digits = 2) {
    // Three digits above 100, where two would turn 336 into 3.4e+02.
    if (std::max(std::abs(lo), std::abs(hi)) >= 100) digits = std::max(digits, 3);
    return number(lo, digits) == number(hi, digits) ? number(lo, digits) : number(lo, digits) + " to " + number(hi, digits);
}

std::string pairwise_range(const OrderFindings& o) {
    if (o.pairwise.empty()) return "-";
    const auto [lo, hi] = std::minmax_element(o.pairwise.begin(), o.pairwise.end());
    return range(*lo, *hi);
}

// The smallest and largest error of the completed runs of one study whose scene label is `scene`.
std::pair<double, double> error_range(const std::vector<Point>& points, const std::string& study, const std::string& scene) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Point& p : points) {
        if (p.study != study || p.scene != scene || !std::isfinite(p.error)) continue;
        lo = std::min(lo, p.error), hi = std::max(hi, p.error);
    }
    return {lo, hi};
}

std::string time_convergence_reading(const AccuracyFindings& f) {
    std::string text;
    const OrderFindings *cw = order_of(f, "four-particles", "coursework"), *so = order_of(f, "four-particles", "second-order");
    if (cw && so) {
        const Point* cw_run = find(f.points, "time: four-particles", "coursework", "fixed", 1.25e-4);
        const Point* so_run = find(f.points, "time: four-particles", "second-order", "fixed", 1.25e-4);
        text += "- **Time convergence, four particles through their landing and first contacts (T = 0.4 s).** The "
                "coursework scheme is " + order_words(cw->fitted) + " (least-squares slope " + number(cw->fitted, 3) +
                ", pairwise orders " + pairwise_range(*cw) + "): its viscous force uses the half-step velocities, and "
                "its walls put a particle on the wall line at the end of the step, both O(Δt). The second-order scheme "
                "predicts the velocities to the whole step for the viscous force and replays a wall crossing on the "
                "constant-acceleration path leap-frog follows, bouncing at the root of that path: its least-squares "
                "slope is " + number(so->fitted, 3) + ", but the order between successive steps ranges from " +
                pairwise_range(*so) + ", so its error does not fall at one rate. The free fall to the bounce is exact "
                "in both schemes (" + number(f.free_fall[0], 2) + " and " + number(f.free_fall[1], 2) +
                " m of round-off over 3000 steps). At Δt = 1.25·10⁻⁴ s the second-order error is " + error_of(so_run) +
                " m against the coursework scheme's " + error_of(cw_run) + " m.\n";
    }
    cw = order_of(f, "dam-break", "coursework"), so = order_of(f, "dam-break", "second-order");
    if (cw && so) {
        const double dt = 1.5625e-5;
        const Point* cw_run = find(f.points, "time: dam-break", "coursework", "fixed", dt);
        const Point* so_run = find(f.points, "time: dam-break", "second-order", "fixed", dt);
        const bool second_worse = cw_run && so_run && so_run->error > cw_run->error;
        text += "- **Time convergence, the dam break (T = 0.1 s).** The coursework scheme is " + order_words(cw->fitted) +
                " (" + number(cw->fitted, 3) + ", pairwise " + pairwise_range(*cw) + "), the second-order scheme " +
                order_words(so->fitted) + " (" + number(so->fitted, 3) + ", pairwise " + pairwise_range(*so) +
                "); at Δt = " + number(dt, 3) + " s their errors are " + error_of(cw_run) + " m and " + error_of(so_run) +
                " m.";
        if (second_worse) {
            text += " Four hundred particles resting on the floor and against the wall chatter against the wall line "
                    "every step (a contact, not a bounce: the constant-acceleration replay and its fallbacks are not "
                    "second order there), and many pairs enter and leave the viscous kernel, whose Laplacian (1 − q) "
                    "has a kink at q = 1. So the second-order scheme is an option for ballistic and bouncing scenes, "
                    "not a new default.";
        }
        text += "\n";
    }
    return text;
}

std::string fixed_against_adaptive_reading(const AccuracyFindings& f) {
    // The largest step at which adaptive mode ends where fixed mode does, to the bit.
    double same = 0;
    for (const Point& p : f.points) {
        if (p.study != "time: dam-break" || p.mode != "fixed" || !std::isfinite(p.error)) continue;
        const Point* adaptive = find(f.points, p.study, p.scheme, "adaptive", p.resolution);
        if (adaptive && adaptive->error == p.error) same = std::max(same, p.resolution);
    }
    const Point* fixed = find(f.points, "time: dam-break", "coursework", "fixed", 1e-3);
    const Point* adaptive = find(f.points, "time: dam-break", "coursework", "adaptive", 1e-3);
    std::string text = "- **Fixed against adaptive.**";
    if (same > 0) {
        text += " Where no limit binds (Δt ≤ " + number(same, 2) +
                " s in the dam break) adaptive mode takes exactly the fixed steps (the same final state, bit for bit).";
    }
    if (fixed && adaptive) {
        text += " At Δt = 10⁻³ s (acoustic number " + number(fixed->result.record.largest_number(0), 2) + ") the fixed run " +
                (fixed->result.stable ? "completes with an error of " + error_of(fixed) + " m"
                                      : std::string("does not complete")) +
                "; the adaptive one, which splits each output interval into steps below its bound, " + error_of(adaptive) +
                " m.";
    }
    // The surge front at its finest resolution: what adaptive steps save against the coursework's
    // fixed acoustic number, for the error against the measurements.
    const Point* fine_fixed = find(f.points, surge_study, "coursework", "fixed", 0.0025);
    const Point* fine_adaptive = find(f.points, surge_study, "coursework", "adaptive", 0.0025);
    if (fine_fixed && fine_adaptive && fine_adaptive->result.steps > 0) {
        text += " In the surge front at h = 0.0025 m, adaptive steps (acoustic number up to " +
                number(fine_adaptive->result.record.largest_number(0), 2) + ") take " +
                number(static_cast<double>(fine_fixed->result.steps) / static_cast<double>(fine_adaptive->result.steps), 2) +
                " times fewer steps than fixed ones at the coursework's acoustic number, for errors against the "
                "measurements of " + error_of(fine_adaptive) + " and " + error_of(fine_fixed) +
                ": the discretisation in time is not what limits that error.";
    }
    return text + "\n";
}

// The consistent model's front against time: where it departs from the measurements, and whether
// a delay of the run accounts for the difference.
std::string front_curves_reading(const std::vector<FrontCurve>& fronts) {
    if (fronts.empty()) return "";
    const FrontCurve &coarse = fronts.front(), &fine = fronts.back();
    const auto each = [&fronts](auto value, int digits) {
        std::string list;
        for (std::size_t k = 0; k < fronts.size(); ++k) {
            list += (k == 0 ? "" : k + 1 == fronts.size() ? " and " : ", ") + number(value(fronts[k]), digits);
        }
        return list;
    };
    const bool falls = fine.raw_error < coarse.raw_error;
    std::string text =
        "- **The consistent model's surge front against time** (water's μ, walls of dummy particles, fixed steps; the "
        "fourth figure). The RMS error of x_front / a is " + each([](const FrontCurve& c) { return c.raw_error; }, 2) +
        " at h = " + each([](const FrontCurve& c) { return c.h; }, 3) + " m: " + (falls ? "falling" : "growing") +
        " with resolution. The measured front "
        "hardly moves between T = " + number(fine.start_times[0], 3) + " and " + number(fine.start_times[1], 3) +
        " (by " + number(fine.measured_start_move, 2) + "), while the runs' fronts move by " +
        each([](const FrontCurve& c) { return c.start_move; }, 2) + "; from T = " + number(speed_from, 3) +
        " on, they move at dZ/dT = " + each([](const FrontCurve& c) { return c.speed; }, 3) +
        " against the measurements' " + number(fine.measured_speed, 3) + ". Delayed by the time that fits the "
        "measurements best, " + each([](const FrontCurve& c) { return c.lag; }, 2) + " in T, the runs are " +
        each([](const FrontCurve& c) { return c.lagged_error; }, 2) + " from them.";
    if (fine.lagged_error < fine.raw_error / 2) {
        text += " So the finest run differs from the experiment mostly in its first moments, the release of the "
                "column, which the runs make instantaneous (a column at rest with no gate)";
        text += fine.raw_error > 0.05 ? ", and without a delay it does not meet the measured front to 0.05." : ".";
    }
    return text + "\n";
}

// The consistent model's resting tank, a clause per smoothing ratio, in the order they were run.
std::string consistent_tank_reading(const std::vector<ConsistentTankFindings>& all) {
    std::vector<double> ratios;
    for (const ConsistentTankFindings& tank : all) {
        if (std::find(ratios.begin(), ratios.end(), tank.ratio) == ratios.end()) ratios.push_back(tank.ratio);
    }
    std::string clauses;
    for (const double ratio : ratios) {
        std::vector<const ConsistentTankFindings*> tanks;
        for (const ConsistentTankFindings& tank : all) {
            if (tank.ratio == ratio) tanks.push_back(&tank);
        }
        std::string errors;
        bool falls = tanks.size() > 1, grows = tanks.size() > 1;
        for (std::size_t k = 0; k < tanks.size(); ++k) {
            errors += std::string(k == 0 ? "" : ", ") +
                      (tanks[k]->stable ? number(100 * tanks[k]->averaged_error, 2) + " %" : "no result") + " at h = " +
                      number(tanks[k]->h, 3) + " m";
            if (k == 0) continue;
            const bool both = tanks[k]->stable && tanks[k - 1]->stable;
            falls = falls && both && tanks[k]->averaged_error < tanks[k - 1]->averaged_error;
            grows = grows && both && tanks[k]->averaged_error > tanks[k - 1]->averaged_error;
        }
        clauses += std::string(clauses.empty() ? "" : "; ") + "with " + number(ratio, 3) +
                   " spacings per smoothing length" + (ratio == ConsistentParams{}.smoothing_ratio ? " (the default)" : "") +
                   ", by " + errors + (falls ? ", falling with resolution" : grows ? ", growing with resolution" : "");
    }
    if (clauses.empty()) return "";
    return "- **Resting tank, consistent model.** On walls of dummy particles, with continuity density and δ = 0.1, "
           "its profile, averaged from 2 to 3 s, misses ρ0 g (H − y), in parts of ρ0 g H, " + clauses + ".\n";
}

std::string surge_and_tank_reading(const AccuracyFindings& f) {
    std::string text;
    const auto [lo, hi] = error_range(f.points, surge_study, "column, mu = 1");
    const auto [water_lo, water_hi] = error_range(f.points, surge_study, "column, mu = 0.001");
    const Point* coarse = find(f.points, surge_study, "coursework", "fixed", 0.02);
    const Point* fine = find(f.points, surge_study, "coursework", "fixed", 0.0025);
    if (std::isfinite(lo)) {
        text += "- **Surge front against Martin & Moyce (1952).** The RMS error of x_front / a over their points is " +
                range(lo, hi) + " with the coursework's μ = 1 Pa s";
        if (coarse && fine && std::isfinite(coarse->error) && std::isfinite(fine->error)) {
            text += std::string(fine->error > coarse->error ? ", and grows" : ", and falls") +
                    " with resolution (coursework scheme, fixed steps: " + error_of(coarse) + " at h = 0.02 m, " +
                    error_of(fine) + " at h = 0.0025 m)";
        }
        if (std::isfinite(water_lo)) text += "; with water's viscosity (μ = 10⁻³ Pa s) it is " + range(water_lo, water_hi);
        text += ". The resting tank says why.";
        text += "\n";
    }
    text += front_curves_reading(f.fronts);
    const std::string heights = column_height_study_of(surge_study);
    const auto [height_lo, height_hi] = error_range(f.points, heights, "column, mu = 1");
    const Point* height_coarse = find(f.points, column_height_study_of(consistent_surge_study), scheme_names[1], "fixed", 0.02);
    const Point* height_fine = find(f.points, column_height_study_of(consistent_surge_study), scheme_names[1], "fixed", 0.0025);
    if (std::isfinite(height_lo) && height_coarse && height_fine) {
        const bool falls = std::isfinite(height_coarse->error) && std::isfinite(height_fine->error) &&
                           height_fine->error < height_coarse->error;
        text += "- **Column height at the wall against Martin & Moyce (1952).** The RMS error of H / 2a over their "
                "points is " + range(height_lo, height_hi) + " with the coursework's μ = 1 Pa s; the consistent "
                "model has " + error_of(height_coarse) + " at h = 0.02 m and " + error_of(height_fine) +
                " at h = 0.0025 m" + (falls ? ", falling with resolution" : "") + ".\n";
    }
    double gradient_lo = INFINITY, gradient_hi = -INFINITY, error_lo = INFINITY, error_hi = -INFINITY;
    std::string denser;
    for (const TankFindings& tank : f.tanks) {
        if (!tank.stable) continue;
        if (tank.layout.h == tank.layout.spacing) {
            gradient_lo = std::min(gradient_lo, tank.gradient[0]), gradient_hi = std::max(gradient_hi, tank.gradient[0]);
            error_lo = std::min(error_lo, tank.error[0]), error_hi = std::max(error_hi, tank.error[0]);
        } else {
            denser += std::string(denser.empty() ? "" : "; ") + number(tank.layout.h / tank.layout.spacing, 2) +
                      " spacings per h: " + number(tank.gradient[0], 3) + ", " + number(tank.gradient[1], 3) + " and " +
                      number(tank.gradient[2], 3) + ", E_p swinging by ±" + number(100 * tank.potential_swing, 2) + " %";
        }
    }
    if (std::isfinite(gradient_lo)) {
        text += "- **Resting tank.** The pressure is not hydrostatic: at the coursework's spacing (h/s = 1) the interior "
                "gradient after 1 s is " + range(gradient_lo, gradient_hi, 3) + " times ρ0 g, and the profile misses "
                "ρ0 g (H − y) by " + range(error_lo, error_hi, 3) + " times ρ0 g H. Nor does it come to rest";
        if (!denser.empty()) text += ": at h = 0.02 m the gradient ratio at 1, 3 and 10 s is, with " + denser;
        text += ". Such ratios are of the order of 2/h (100 at h = 0.02 m), what the model's pressure force "
                "predicts, not a defect of the code: model.md's ∇φ_p = −30/(πh³) r_ij (1 − q)²/q is h times the "
                "gradient of the two-dimensional spiky kernel 10/(πh²)(1 − q)³, and the (p_i + p_j)/2 form recovers "
                "half of −∇p, so the force is h/2 of −∇p and the fluid must build a pressure gradient 2/h times the "
                "hydrostatic one to hold itself up, by compressing (the table's largest density deviations). The same "
                "weak pressure force slows the dam-break front, the more so the finer h. `sph-vis` keeps the model by "
                "default, as it must.\n";
    }
    // The runs that completed, from the largest step down.
    std::vector<AccuracyFindings::EnergyError> energy;
    for (const auto& run : f.consistent_energy) {
        if (std::isfinite(run.error)) energy.push_back(run);
    }
    if (energy.size() > 1) {
        std::vector<double> orders;
        for (std::size_t k = 0; k + 1 < energy.size(); ++k) {
            orders.push_back(std::log(energy[k].error / energy[k + 1].error) / std::log(energy[k].dt / energy[k + 1].dt));
        }
        const auto [lo, hi] = std::minmax_element(orders.begin(), orders.end());
        text += "- **Energy, consistent model.** Without viscosity, artificial viscosity or walls, in summation density "
                "(whose noisy start stores energy; continuity density starts the drop at rest), the largest error of "
                "E_k + the stored elastic energy falls from " + number(100 * energy.front().error / energy.front().initial, 2) +
                " % at dt = " + number(energy.front().dt, 3) + " s to " +
                number(100 * energy.back().error / energy.back().initial, 2) + " % at dt = " + number(energy.back().dt, 3) +
                " s, with pairwise orders " + range(*lo, *hi) + "." +
                (energy.size() < f.consistent_energy.size() ? " Larger steps went unstable (the table)." : "") + "\n";
    }
    return text + consistent_tank_reading(f.consistent_tanks);
}

}  // namespace

std::string accuracy_reading(const AccuracyFindings& findings) {
    return "## Reading\n\n" + time_convergence_reading(findings) + fixed_against_adaptive_reading(findings) +
           surge_and_tank_reading(findings);
}

}  // namespace sph::study
