#pragma once
// Ticks a reader takes in at a glance: 1, 2 or 5 times a power of ten, labelled with as many
// decimals as the step needs. The charts' axes and the frames' colour bar share them.

#include <string>
#include <vector>

namespace sph::render {

struct NiceScale {
    double lo = 0, hi = 1;  ///< the range the ticks span (widened to them when asked)
    int decimals = 0;       ///< that the step needs
    std::vector<double> ticks;
    std::vector<std::string> labels;
};

/// About `intervals` steps over [lo, hi]. With `widen`, the range grows to the ticks just outside
/// it; without, the ticks are those inside [lo, hi] and the range stays as given.
NiceScale nice_scale(double lo, double hi, int intervals, bool widen);

/// `value` with `decimals` decimals, or in 3 significant digits with an exponent when very large
/// or very small.
std::string tick_label(double value, int decimals);

}  // namespace sph::render
