#include "sph/render/nice_scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sph::render {

std::string tick_label(double value, int decimals) {
    char text[32];
    if (value != 0 && (std::abs(value) >= 1e5 || std::abs(value) < 1e-4)) {
        std::snprintf(text, sizeof text, "%.3g", value);
    } else {
        std::snprintf(text, sizeof text, "%.*f", decimals, value);
    }
    return text;
}

NiceScale nice_scale(double lo, double hi, int intervals, bool widen) {
    NiceScale scale;
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(std::abs(lo), std::abs(hi)) || hi == lo) {
        const double spread = lo != 0 ? 0.1 * std::abs(lo) : 1.0;
        lo -= spread;
        hi += spread;
    }
    const double raw = (hi - lo) / std::max(1, intervals), magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    const double fraction = raw / magnitude;
    const double step = (fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10) * magnitude;
    // Tick k sits at k * step: the first and last k inside (or, widened, just around) the range.
    // A relative slack keeps a range end that is a tick in rounding (3.5 / 0.5) from being lost.
    const double slack = 1e-9;
    const double first = widen ? std::floor(lo / step + slack) : std::ceil(lo / step - slack);
    const double last = widen ? std::ceil(hi / step - slack) : std::floor(hi / step + slack);
    scale.lo = widen ? first * step : lo;
    scale.hi = widen ? last * step : hi;
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step))));
    scale.decimals = decimals;
    for (double k = first; k <= last; ++k) {
        const double tick = k == 0 ? 0.0 : k * step;
        scale.ticks.push_back(tick);
        scale.labels.push_back(tick_label(tick, decimals));
    }
    return scale;
}

}  // namespace sph::render
