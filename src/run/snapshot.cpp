#include "sph/run/snapshot.hpp"

#include <algorithm>

namespace sph {

void copy_owned(const Particles& from, const std::vector<std::uint8_t>& owned, std::size_t owned_count,
                const std::vector<double>* ax, const std::vector<double>* ay, const std::vector<double>* rho_offset,
                Particles& into) {
    into.resize(owned_count);
    std::size_t k = 0;
    for (std::size_t i = 0; i < from.size(); ++i) {
        if (!owned[i]) continue;
        into.x[k] = from.x[i];
        into.y[k] = from.y[i];
        into.vx[k] = from.vx[i];
        into.vy[k] = from.vy[i];
        into.id[k] = from.id[i];
        if (ax != nullptr) {
            into.ax[k] = (*ax)[i];
            into.ay[k] = (*ay)[i];
        }
        if (rho_offset != nullptr) into.rho_offset[k] = (*rho_offset)[i];
        ++k;
    }
}

}  // namespace sph
