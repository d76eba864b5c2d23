#include "sph/model/pair_loop.hpp"

#include <array>
#include <cmath>
#include <tuple>
#include <type_traits>
#include <utility>

#include "sph/data/names.hpp"
#include "sph/model/terms.hpp"

namespace sph {
namespace {

template <typename... Evaluators>
struct TermList {};

/// Every evaluator of terms.hpp, in the order their forces are added. Adding a term is one
/// evaluator there, its place here and its word in names.hpp.
using AllTerms = TermList<PressureForce, ViscousForce, GravityForce>;

template <typename... Evaluators>
constexpr std::uint32_t kinds_of(TermList<Evaluators...>) {
    return (0u | ... | (1u << static_cast<unsigned>(Evaluators::kind)));
}
static_assert(kinds_of(AllTerms{}) == all_of<Term>().bits(), "every Term needs exactly one evaluator in AllTerms");

}  // namespace

class Accelerations::Pass {
public:
    virtual ~Pass() = default;
    virtual void run(Particles& particles, const CellGrid& grid, const PairFields& fields) const = 0;
};

namespace {

// The loop for the evaluators Ts, in this order. It walks the cells with plain loops rather than
// through a visitor taking a lambda: with the lambda, GCC 12 kept the array pointers in memory and
// the pass ran twice as slow. Candidates outside the support add exact zeros, which leave a sum's
// bits unchanged: the result is the same as visiting only the interacting pairs, in the same order.
template <typename... Ts>
class PassOf final : public Accelerations::Pass {
public:
    PassOf(const ModelParams& params, const Kernels& kernels) : kernels_(kernels), terms_(Ts({params, kernels_})...) {}

    void run(Particles& particles, const CellGrid& grid, const PairFields& fields) const override {
        constexpr bool any_pairwise = (false || ... || Ts::pairwise);
        if constexpr (any_pairwise) {
            pair_pass(particles, grid, fields, std::index_sequence_for<Ts...>{});
        } else {
            body_pass(particles, fields, std::index_sequence_for<Ts...>{});
        }
    }

private:
    template <std::size_t... I>
    void pair_pass(Particles& particles, const CellGrid& grid, const PairFields& fields, std::index_sequence<I...>) const {
        double* __restrict ax = particles.ax.data();
        double* __restrict ay = particles.ay.data();
        const double h2 = kernels_.h2, inverse_h = kernels_.inverse_h;
        // Local copies of the terms and the arrays: GCC 12 then keeps more of them in registers
        // (the inner loop is 57 instructions instead of 61; without copies the pass ran 4 % more
        // instructions than the hand-written loop it replaced, with them 1 % fewer, callgrind).
        const std::tuple<Ts...> terms = terms_;
        const PairFields f = fields;
        for (const Cell& cell : grid.cells()) {
            const Neighbourhood around = cell.around;
            for (std::uint32_t i = cell.particles.begin; i < cell.particles.end; ++i) {
                const double xi = f.x[i], yi = f.y[i];
                const std::tuple<typename Ts::Own...> own{std::get<I>(terms).own(i, f)...};
                std::tuple<typename Ts::Sum...> sum{};
                for (int k = 0; k < around.count; ++k) {
                    const std::uint32_t end = around.rows[k].end;
                    for (std::uint32_t j = around.rows[k].begin; j < end; ++j) {
                        const double dx = xi - f.x[j];
                        const double dy = yi - f.y[j];
                        const double r2 = dx * dx + dy * dy;
                        const bool in_support = (r2 < h2) & (j != i);
                        const PairGeometry pair{dx, dy, r2, std::sqrt(r2) * inverse_h, in_support};
                        (add(std::get<I>(terms), std::get<I>(sum), std::get<I>(own), pair, j, f), ...);
                    }
                }
                Force force;
                (std::get<I>(terms).apply(std::get<I>(sum), std::get<I>(own), f.rho[i], i, force), ...);
                ax[i] = force.x / f.rho[i];
                ay[i] = force.y / f.rho[i];
            }
        }
    }

    // No pair term: each particle on its own.
    template <std::size_t... I>
    void body_pass(Particles& particles, const PairFields& f, std::index_sequence<I...>) const {
        for (std::uint32_t i = 0; i < particles.size(); ++i) {
            const std::tuple<typename Ts::Own...> own{std::get<I>(terms_).own(i, f)...};
            Force force;
            (std::get<I>(terms_).apply(typename Ts::Sum{}, std::get<I>(own), f.rho[i], i, force), ...);
            particles.ax[i] = force.x / f.rho[i];
            particles.ay[i] = force.y / f.rho[i];
        }
    }

    template <typename T, typename Sum, typename Own>
    static void add(const T& term, Sum& sum, const Own& own, const PairGeometry& pair, std::uint32_t j, const PairFields& f) {
        if constexpr (T::pairwise) term.add(sum, own, pair, j, f);
    }

    Kernels kernels_;
    std::tuple<Ts...> terms_;
};

// The pass for the subset of AllTerms whose kinds are the bits of Mask.
template <std::uint32_t Mask, typename Chosen, typename Rest>
struct Select;
template <std::uint32_t Mask, typename... Chosen>
struct Select<Mask, TermList<Chosen...>, TermList<>> {
    using type = PassOf<Chosen...>;
};
template <std::uint32_t Mask, typename... Chosen, typename T, typename... Rest>
struct Select<Mask, TermList<Chosen...>, TermList<T, Rest...>> {
    static constexpr bool wanted = ((Mask >> static_cast<unsigned>(T::kind)) & 1u) != 0;
    using type = typename Select<Mask, std::conditional_t<wanted, TermList<Chosen..., T>, TermList<Chosen...>>,
                                 TermList<Rest...>>::type;
};

using Factory = std::unique_ptr<Accelerations::Pass> (*)(const ModelParams&, const Kernels&);

template <typename P>
std::unique_ptr<Accelerations::Pass> make(const ModelParams& params, const Kernels& kernels) {
    return std::make_unique<P>(params, kernels);
}

template <std::uint32_t... Masks>
constexpr std::array<Factory, sizeof...(Masks)> factories(std::integer_sequence<std::uint32_t, Masks...>) {
    return {&make<typename Select<Masks, TermList<>, AllTerms>::type>...};
}

// One loop per subset of the terms, indexed by the subset's bits (Terms::bits).
constexpr auto pass_for = factories(std::make_integer_sequence<std::uint32_t, all_of<Term>().bits() + 1>{});

}  // namespace

Accelerations::Accelerations(const ModelParams& params, const Terms& terms)
    : pass_(pass_for[terms.bits()](params, Kernels(params.h))) {}

Accelerations::~Accelerations() = default;
Accelerations::Accelerations(Accelerations&&) noexcept = default;
Accelerations& Accelerations::operator=(Accelerations&&) noexcept = default;

void Accelerations::compute(Particles& particles, const CellGrid& grid, const std::vector<double>& volume,
                            const double* viscous_vx, const double* viscous_vy) const {
    const PairFields fields{particles.x.data(),   particles.y.data(), viscous_vx,   viscous_vy,
                            particles.p.data(),   particles.rho.data(), volume.data()};
    pass_->run(particles, grid, fields);
}

}  // namespace sph
