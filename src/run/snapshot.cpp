#include "sph/run/snapshot.hpp"

namespace sph {

void copy_owned(const Particles& from, const std::vector<std::uint8_t>* owned, std::size_t owned_count,
                const std::vector<double>* ax, const std::vector<double>* ay, Particles& into) {
    if (owned == nullptr) {
        into.x = from.x;
        into.y = from.y;
        into.vx = from.vx;
        into.vy = from.vy;
        into.id = from.id;
        into.rho.resize(from.size());
        into.p.resize(from.size());
        if (ax != nullptr) {
            into.ax = *ax;
            into.ay = *ay;
        } else {
            into.ax.resize(from.size());
            into.ay.resize(from.size());
        }
        return;
    }
    into.resize(owned_count);
    std::size_t k = 0;
    for (std::size_t i = 0; i < from.size(); ++i) {
        if (!(*owned)[i]) continue;
        into.x[k] = from.x[i];
        into.y[k] = from.y[i];
        into.vx[k] = from.vx[i];
        into.vy[k] = from.vy[i];
        into.id[k] = from.id[i];
        if (ax != nullptr) {
            into.ax[k] = (*ax)[i];
            into.ay[k] = (*ay)[i];
        }
        ++k;
    }
}

}  // namespace sph
