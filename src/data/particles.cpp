#include "sph/data/particles.hpp"

#include <type_traits>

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

namespace {

// Every field of a particle, once: `travels(member)` for those that move with it (the state, and
// the derived fields `carried` names), `stays(member)` for the others.
template <typename Travels, typename Stays>
void for_each_field(Carried carried, Travels&& travels, Stays&& stays) {
    for (auto member : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy}) travels(member);
    travels(&Particles::id);
    for (auto [member, carry] : {std::pair{&Particles::rho, carried.density_and_pressure},
                                 {&Particles::p, carried.density_and_pressure},
                                 {&Particles::ax, carried.accelerations},
                                 {&Particles::ay, carried.accelerations},
                                 {&Particles::rho_offset, carried.density_offset}}) {
        if (carry) {
            travels(member);
        } else {
            stays(member);
        }
    }
}

// Reorders the state (positions, velocities, ids) and the fields `carried` names, each written
// into the vector `buffer_for(member)` gives and then swapped with it; the other fields take the
// new size. After a swap the buffer holds the field as it was.
template <typename BufferFor>
void reorder_fields(Particles& particles, const std::vector<std::uint32_t>& order, Carried carried,
                    const Threading& threading, BufferFor&& buffer_for) {
    const std::size_t n = order.size();
    const auto reorder = [&](auto member) {
        auto& field = particles.*member;
        auto& into = buffer_for(member);
        into.resize(n);
        for_shares_of(n, threading, [&](std::size_t begin, std::size_t end) {
            for (std::size_t k = begin; k < end; ++k) into[k] = field[order[k]];
        });
        field.swap(into);
    };
    for_each_field(carried, reorder, [&](auto member) { (particles.*member).resize(n); });
}

}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::int64_t>& id_scratch, Carried carried, const Threading& threading) {
    // One field at a time through the one scratch buffer: a buffer per field would double the
    // memory of the fields.
    reorder_fields(*this, order, carried, threading, [&](auto member) -> auto& {
        if constexpr (std::is_same_v<decltype(member), std::vector<std::int64_t> Particles::*>) {
            return id_scratch;
        } else {
            return scratch;
        }
    });
}

void Particles::permute_keeping(const std::vector<std::uint32_t>& order, Particles& before, Carried carried,
                                const Threading& threading) {
    reorder_fields(*this, order, carried, threading, [&before](auto member) -> auto& { return before.*member; });
}

void Particles::swap_fields(Particles& other, Carried carried) {
    for_each_field(
        carried, [&](auto member) { (this->*member).swap(other.*member); }, [](auto) {});
}

}  // namespace sph
