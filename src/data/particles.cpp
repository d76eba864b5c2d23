#include "sph/data/particles.hpp"

namespace sph {

void Particles::resize(std::size_t n) {
    for (auto* field : {&x, &y, &vx, &vy, &rho, &p, &ax, &ay}) field->resize(n);
    id.resize(n);
}

void Particles::remove(const std::vector<std::uint8_t>& gone) {
    const auto close_up = [&gone](auto& field) {
        std::size_t kept = 0;
        for (std::size_t k = 0; k < field.size(); ++k) {
            if (!gone[k]) field[kept++] = field[k];
        }
        field.resize(kept);
    };
    for (auto* field : {&x, &y, &vx, &vy, &rho, &p, &ax, &ay}) close_up(*field);
    close_up(id);
}

void Particles::permute(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::int64_t>& id_scratch) {
    const std::size_t n = order.size();
    for (auto* field : {&x, &y, &vx, &vy, &rho, &p, &ax, &ay}) {
        scratch.resize(n);  // after a swap, scratch holds the previous field's buffer and size
        for (std::size_t k = 0; k < n; ++k) scratch[k] = (*field)[order[k]];
        field->swap(scratch);
    }
    id_scratch.resize(n);
    for (std::size_t k = 0; k < n; ++k) id_scratch[k] = id[order[k]];
    id.swap(id_scratch);
}

}  // namespace sph
