#include "sph/data/particles.hpp"

#include "sph/data/thread_shares.hpp"

namespace sph {

void Particles::resize(std::size_t n) {
    for (auto* field : {&x, &y, &vx, &vy, &rho, &p, &ax, &ay, &rho_offset}) field->resize(n);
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
    for (auto* field : {&x, &y, &vx, &vy, &rho, &p, &ax, &ay, &rho_offset}) close_up(*field);
    close_up(id);
}

void Particles::permute(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::int64_t>& id_scratch, Carried carried, const Threading& threading) {
    const std::size_t n = order.size();
    const auto reorder = [&](auto& field, auto& into) {
        into.resize(n);  // after a swap, `into` holds the previous field's buffer and size
        // One field at a time through the one scratch buffer: a buffer per field would double
        // the memory of the fields.
        for_shares_of(n, threading, [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) into[k] = field[order[k]];
        });
        field.swap(into);
    };
    for (auto* field : {&x, &y, &vx, &vy}) reorder(*field, scratch);
    reorder(id, id_scratch);
    for (auto [field, carry] : {std::pair{&rho, carried.density_and_pressure},
                                {&p, carried.density_and_pressure},
                                {&ax, carried.accelerations},
                                {&ay, carried.accelerations},
                                {&rho_offset, carried.density_offset}}) {
        if (carry) {
            reorder(*field, scratch);
        } else {
            field->resize(n);
        }
    }
}

}  // namespace sph
