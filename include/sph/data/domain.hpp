#pragma once

namespace sph {

/// The box the fluid lives in, [x0, x1] x [y0, y1] [m]; all four sides are walls (model.md: the
/// unit box by default). The cell grid is anchored at its corner (x0, y0).
struct Domain {
    double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;

    double width() const { return x1 - x0; }
    double height() const { return y1 - y0; }
    bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

}  // namespace sph
