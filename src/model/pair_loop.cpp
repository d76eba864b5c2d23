#include "sph/model/pair_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "sph/data/names.hpp"
#include "sph/model/consistent_terms.hpp"
#include "sph/model/terms.hpp"

namespace sph {
namespace {

template <typename... Evaluators>
struct TermList {};

/// Each model's evaluators, in the order their forces are added: the coursework's of terms.hpp,
/// the consistent model's of consistent_terms.hpp. Adding a term is one evaluator there, its place
/// here and, if the `terms` key names it, its word in names.hpp.
using CourseworkTerms = TermList<PressureForce, ViscousForce, GravityForce>;
using ConsistentTerms =
    TermList<SymmetricPressureForce, ArtificialViscosity, LaminarViscosity, GravityForce, DensityDiffusion>;

template <typename... Evaluators>
constexpr std::uint32_t bits_of(TermList<Evaluators...>) {
    return (0u | ... | (1u << Evaluators::bit));
}
static_assert(bits_of(CourseworkTerms{}) == all_of<Term>().bits(), "every Term needs exactly one coursework evaluator");
constexpr std::uint32_t artificial_viscosity_bit = 1u << ArtificialViscosity::bit;
constexpr std::uint32_t density_diffusion_bit = 1u << DensityDiffusion::bit;
static_assert(bits_of(ConsistentTerms{}) == (all_of<Term>().bits() | artificial_viscosity_bit | density_diffusion_bit),
              "every Term, the artificial viscosity and the density diffusion need exactly one consistent evaluator");

template <typename T>
constexpr bool changes_density = requires { T::changes_density; };

}  // namespace

class Accelerations::Pass {
public:
    virtual ~Pass() = default;
    /// `density_rate`: where the density's rate goes, one per particle, for a pass that has one.
    virtual void run(Particles& particles, const RowBands& bands, const PairFields& fields, const WallInputs* walls,
                     double* density_rate) = 0;
};

namespace {

// The loop for the evaluators Ts, in this order, over the step's interacting pairs. Each pair is
// visited once and gives both of its particles their terms; a particle's sums are complete when
// its own turn ends, because its partners below it have added theirs before (pair_list.hpp).
template <typename... Ts>
class PassOf final : public Accelerations::Pass {
public:
    PassOf(const Scene& scene, const Kernels& kernels) : kernels_(kernels), terms_(Ts({scene, scene.params, kernels_})...) {}

    void run(Particles& particles, const RowBands& bands, const PairFields& fields, const WallInputs* walls,
             double* density_rate) override {
        constexpr bool any_pairwise = (false || ... || Ts::pairwise);
        if constexpr (any_pairwise) {
            pair_pass(particles, bands, fields, walls, density_rate, std::index_sequence_for<Ts...>{});
        } else {
            body_pass(particles, fields, std::index_sequence_for<Ts...>{});
        }
    }

private:
    // A pair term's sums, one per particle; nothing for a body term.
    template <typename T>
    using SumsOf = std::conditional_t<T::pairwise, std::vector<typename T::Sum>, std::monostate>;

    template <std::size_t... I>
    void pair_pass(Particles& particles, const RowBands& bands, const PairFields& fields, const WallInputs* walls,
                   double* density_rate, std::index_sequence<I...>) {
        const auto n = static_cast<std::uint32_t>(particles.size());
        const std::tuple<typename Ts::Sum*...> sums{prepare<Ts>(std::get<I>(sums_), n)...};
        // The loop with walls and the one without are separate, so that the latter tests nothing.
        bands.for_each([&](std::size_t b) {
            const RowBand* below = b > 0 ? &bands[b - 1] : nullptr;
            if (walls) {
                band_pass<true>(particles, below, bands[b], sums, fields, walls, density_rate, std::index_sequence<I...>{});
            } else {
                band_pass<false>(particles, below, bands[b], sums, fields, walls, density_rate, std::index_sequence<I...>{});
            }
        });
    }

    // The pairs of one band (row_bands.hpp): first, on its particles, the terms of their partners
    // in the band below; then its own particles, giving nothing to partners in the band above.
    template <bool WithWalls, std::size_t... I>
    void band_pass(Particles& particles, const RowBand* below, const RowBand& band,
                   const std::tuple<typename Ts::Sum*...>& sums, const PairFields& fields, const WallInputs* walls,
                   double* __restrict density_rate, std::index_sequence<I...> terms_index) const {
        (clear<Ts>(std::get<I>(sums), band.slots), ...);
        // Local copies of the terms and the arrays: GCC 12 then keeps more of them in registers.
        const std::tuple<Ts...> terms = terms_;
        const PairFields f = fields;
        const double inverse_h = kernels_.inverse_h;
        if (below) {
            const std::size_t* first = below->pairs.first.data();
            const std::uint32_t* partner = below->pairs.partner.data();
            for (std::uint32_t i = below->last_row_slot; i < below->slots.end; ++i) {
                const std::tuple<typename Ts::Own...> own{std::get<I>(terms).own(i, f)...};
                std::tuple<typename Ts::Sum...> discarded{};  // i's own sums are that band's to make
                const std::size_t begin = first[i - below->slots.begin], end = first[i - below->slots.begin + 1];
                for (std::size_t k = partners_from(partner, begin, end, band.slots.begin); k < end; ++k) {
                    visit<true>(terms, discarded, sums, own, f, f.x[i], f.y[i], partner[k], inverse_h, terms_index);
                }
            }
        }
        double* __restrict ax = particles.ax.data();
        double* __restrict ay = particles.ay.data();
        const std::size_t* first = band.pairs.first.data();
        const std::uint32_t* partner = band.pairs.partner.data();
        const std::uint32_t base = band.slots.begin, above_band = band.slots.end;
        // Only the particles of the last row have partners in the band above: the other rows run
        // a loop that need not look.
        const auto particle = [&]<bool LastRow>(std::uint32_t i, std::bool_constant<LastRow>) {
            const double xi = f.x[i], yi = f.y[i];
            const std::tuple<typename Ts::Own...> own{std::get<I>(terms).own(i, f)...};
            std::tuple<typename Ts::Sum...> sum{load<Ts>(std::get<I>(sums), i)...};
            const std::size_t begin = first[i - base], end = first[i - base + 1];
            const std::size_t mine = LastRow ? partners_from(partner, begin, end, above_band) : end;
            for (std::size_t k = begin; k < mine; ++k) {
                visit<true>(terms, sum, sums, own, f, xi, yi, partner[k], inverse_h, terms_index);
            }
            if constexpr (LastRow) {
                for (std::size_t k = mine; k < end; ++k) {
                    visit<false>(terms, sum, sums, own, f, xi, yi, partner[k], inverse_h, terms_index);
                }
            }
            if constexpr (WithWalls) {
                const WallPairs& wall = walls->pairs;
                // A wall partner is visited as a fluid one whose own sums are not kept, from the walls' fields.
                for (std::size_t k = wall.first[i]; k < wall.first[i + 1]; ++k) {
                    visit<false>(terms, sum, sums, own, walls->fields, xi, yi, wall.partner[k], inverse_h, terms_index);
                }
            }
            Force force;
            (std::get<I>(terms).apply(std::get<I>(sum), std::get<I>(own), f.rho[i], i, force), ...);
            ax[i] = force.x / f.rho[i];
            ay[i] = force.y / f.rho[i];
            if constexpr ((false || ... || changes_density<Ts>)) density_rate[i] = force.density;
        };
        const std::uint32_t last_row = band.last_row_slot;
        for (std::uint32_t i = base; i < last_row; ++i) particle(i, std::false_type{});
        for (std::uint32_t i = last_row; i < above_band; ++i) particle(i, std::true_type{});
    }

    // The first of the increasing partners [begin, end) that is at least `slot`.
    static std::size_t partners_from(const std::uint32_t* partner, std::size_t begin, std::size_t end,
                                     std::uint32_t slot) {
        return static_cast<std::size_t>(std::lower_bound(partner + begin, partner + end, slot) - partner);
    }

    // The terms of the pair (i, j) into i's sums `on_i` and, with ToJ, into j's slot of `sums`.
    template <bool ToJ, std::size_t... I>
    static void visit(const std::tuple<Ts...>& terms, std::tuple<typename Ts::Sum...>& on_i,
                      const std::tuple<typename Ts::Sum*...>& sums, const std::tuple<typename Ts::Own...>& own,
                      const PairFields& f, double xi, double yi, std::uint32_t j, double inverse_h,
                      std::index_sequence<I...>) {
        const double dx = xi - f.x[j];
        const double dy = yi - f.y[j];
        const double r2 = dx * dx + dy * dy;
        const PairGeometry pair{dx, dy, r2, std::sqrt(r2) * inverse_h};
        const std::tuple<typename Ts::Own...> other{std::get<I>(terms).own(j, f)...};
        std::tuple<typename Ts::Sum...> elsewhere{};
        if constexpr (ToJ) {
            (add<Ts>(std::get<I>(terms), std::get<I>(on_i), slot<Ts>(std::get<I>(sums), j, std::get<I>(elsewhere)),
                     std::get<I>(own), std::get<I>(other), pair),
             ...);
        } else {
            (add<Ts>(std::get<I>(terms), std::get<I>(on_i), std::get<I>(elsewhere), std::get<I>(own),
                     std::get<I>(other), pair),
             ...);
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

    // Room for every particle's sums; each band clears its own.
    template <typename T>
    static typename T::Sum* prepare(SumsOf<T>& sums, std::uint32_t n) {
        if constexpr (T::pairwise) {
            sums.resize(n);
            return sums.data();
        } else {
            return nullptr;
        }
    }
    template <typename T>
    static void clear(typename T::Sum* sums, IndexRange slots) {
        if constexpr (T::pairwise) std::fill(sums + slots.begin, sums + slots.end, typename T::Sum{});
    }
    template <typename T>
    static typename T::Sum load(const typename T::Sum* sums, std::uint32_t i) {
        if constexpr (T::pairwise) {
            return sums[i];
        } else {
            return {};
        }
    }

    template <typename T>
    static typename T::Sum& slot(typename T::Sum* sums, std::uint32_t j, typename T::Sum& elsewhere) {
        if constexpr (T::pairwise) {
            return sums[j];
        } else {
            return elsewhere;
        }
    }
    template <typename T>
    static void add(const T& term, typename T::Sum& on_i, typename T::Sum& on_j, const typename T::Own& i,
                    const typename T::Own& j, const PairGeometry& pair) {
        if constexpr (T::pairwise) term.add(on_i, on_j, i, j, pair);
    }

    Kernels kernels_;
    std::tuple<Ts...> terms_;
    std::tuple<SumsOf<Ts>...> sums_;  // scratch, kept between steps so that a step allocates nothing
};

// The pass for the evaluators of a model's list whose bits are in Mask.
template <std::uint32_t Mask, typename Chosen, typename Rest>
struct Select;
template <std::uint32_t Mask, typename... Chosen>
struct Select<Mask, TermList<Chosen...>, TermList<>> {
    using type = PassOf<Chosen...>;
};
template <std::uint32_t Mask, typename... Chosen, typename T, typename... Rest>
struct Select<Mask, TermList<Chosen...>, TermList<T, Rest...>> {
    static constexpr bool wanted = ((Mask >> T::bit) & 1u) != 0;
    using type = typename Select<Mask, std::conditional_t<wanted, TermList<Chosen..., T>, TermList<Chosen...>>,
                                 TermList<Rest...>>::type;
};

using Factory = std::unique_ptr<Accelerations::Pass> (*)(const Scene&, const Kernels&);

template <typename P>
std::unique_ptr<Accelerations::Pass> make(const Scene& scene, const Kernels& kernels) {
    return std::make_unique<P>(scene, kernels);
}

template <typename List, std::uint32_t... Masks>
constexpr std::array<Factory, sizeof...(Masks)> factories(std::integer_sequence<std::uint32_t, Masks...>) {
    return {&make<typename Select<Masks, TermList<>, List>::type>...};
}

// One loop per subset of a model's evaluators, indexed by the subset's bits.
template <typename List>
constexpr auto pass_for = factories<List>(std::make_integer_sequence<std::uint32_t, bits_of(List{}) + 1>{});

std::unique_ptr<Accelerations::Pass> pass_of(const Scene& scene) {
    const Kernels kernels(support_radius(scene));
    if (scene.model == Model::coursework) return pass_for<CourseworkTerms>[scene.terms.bits()](scene, kernels);
    const std::uint32_t mask = scene.terms.bits() | (scene.consistent.alpha > 0 ? artificial_viscosity_bit : 0u) |
                               (diffuses_density(scene) ? density_diffusion_bit : 0u);
    return pass_for<ConsistentTerms>[mask](scene, kernels);
}

}  // namespace

Accelerations::Accelerations(const Scene& scene) : pass_(pass_of(scene)) {}

Accelerations::~Accelerations() = default;
Accelerations::Accelerations(Accelerations&&) noexcept = default;
Accelerations& Accelerations::operator=(Accelerations&&) noexcept = default;

void Accelerations::compute(Particles& particles, const RowBands& bands, const PairInputs& inputs,
                            const double* viscous_vx, const double* viscous_vy, const WallInputs* walls) {
    const PairFields fields{particles.x.data(),   particles.y.data(),   viscous_vx,
                            viscous_vy,           particles.p.data(),   particles.rho.data(),
                            inputs.volume.data(), inputs.pressure_term.data(), inputs.mass};
    pass_->run(particles, bands, fields, walls, inputs.density_rate);
}

}  // namespace sph
