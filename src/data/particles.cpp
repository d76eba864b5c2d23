#include "sph/data/particles.hpp"

#include <array>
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

// The fields that carry a particle's state from step to step, besides its id.
constexpr std::array state_fields = {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy};

// The derived fields: `travels(member)` for those that move with the particle (the ones `carried`
// names), `stays(member)` for the others.
template <typename Travels, typename Stays>
void for_each_derived_field(Carried carried, Travels&& travels, Stays&& stays) {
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

// Every field of a particle, once: the state and the id travel, and the derived fields as
// for_each_derived_field says.
template <typename Travels, typename Stays>
void for_each_field(Carried carried, Travels&& travels, Stays&& stays) {
    for (auto member : state_fields) travels(member);
    travels(&Particles::id);
    for_each_derived_field(carried, travels, stays);
}

// One field reordered into `into`, which is then swapped with it: afterwards `into` holds the
// field as it was.
template <typename Field>
void reorder_field(Field& field, Field& into, const std::vector<std::uint32_t>& order, const Threading& threading) {
    into.resize(order.size());
    for_shares_of(order.size(), threading, [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) into[k] = field[order[k]];
    });
    field.swap(into);
}

}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order, std::vector<double>& scratch,
                        std::vector<std::int64_t>& id_scratch, Carried carried, const Threading& threading) {
    // One field at a time through the one scratch buffer: a buffer per field would double the
    // memory of the fields.
    const auto reorder = [&](auto member) {
        if constexpr (std::is_same_v<decltype(member), std::vector<std::int64_t> Particles::*>) {
            reorder_field(this->*member, id_scratch, order, threading);
        } else {
            reorder_field(this->*member, scratch, order, threading);
        }
    };
    for_each_field(carried, reorder, [&](auto member) { (this->*member).resize(order.size()); });
}

void Particles::permute_keeping(const std::vector<std::uint32_t>& order, Particles& before, Carried carried,
                                const Threading& threading) {
    // The state and the ids in one pass, which reads each particle's place in the old order once
    // for its five fields (callgrind, BM_Step: 31 instructions a particle as five passes).
    const std::size_t n = order.size();
    for (auto member : state_fields) (before.*member).resize(n);
    before.id.resize(n);
    const std::uint32_t* __restrict from = order.data();
    const double* __restrict x_in = x.data();
    const double* __restrict y_in = y.data();
    const double* __restrict vx_in = vx.data();
    const double* __restrict vy_in = vy.data();
    const std::int64_t* __restrict id_in = id.data();
    double* __restrict x_out = before.x.data();
    double* __restrict y_out = before.y.data();
    double* __restrict vx_out = before.vx.data();
    double* __restrict vy_out = before.vy.data();
    std::int64_t* __restrict id_out = before.id.data();
    for_shares_of(n, threading, [=](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
            const std::uint32_t i = from[k];
            x_out[k] = x_in[i];
            y_out[k] = y_in[i];
            vx_out[k] = vx_in[i];
            vy_out[k] = vy_in[i];
            id_out[k] = id_in[i];
        }
    });
    for (auto member : state_fields) (this->*member).swap(before.*member);
    id.swap(before.id);
    for_each_derived_field(
        carried, [&](auto member) { reorder_field(this->*member, before.*member, order, threading); },
        [&](auto member) { (this->*member).resize(n); });
}

void Particles::swap_fields(Particles& other, Carried carried) {
    for_each_field(
        carried, [&](auto member) { (this->*member).swap(other.*member); }, [](auto) {});
}

}  // namespace sph
