#pragma once
// The words of the scene's enumerations, one table per enumeration. The scene reader parses with
// them, and the help text, the error messages, run.json and the frames print them: each word is
// written once, here.

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "sph/data/scene.hpp"

namespace sph {

template <typename Enum>
struct Word {
    Enum value;
    std::string_view word;
};

/// Names<Enum>::words lists every value of Enum with its word, in the order of the enumeration.
template <typename Enum>
struct Names;

template <>
struct Names<Model> {
    static constexpr std::array<Word<Model>, 2> words{
        {{Model::coursework, "coursework"}, {Model::consistent, "consistent"}}};
};
template <>
struct Names<WallMode> {
    static constexpr std::array<Word<WallMode>, 4> words{
        {{WallMode::clamp, "clamp"}, {WallMode::approach, "approach"}, {WallMode::none, "none"},
         {WallMode::dummy_particles, "dummy-particles"}}};
};
template <>
struct Names<WallSlip> {
    static constexpr std::array<Word<WallSlip>, 2> words{
        {{WallSlip::free_slip, "free-slip"}, {WallSlip::no_slip, "no-slip"}}};
};
template <>
struct Names<DensityMode> {
    static constexpr std::array<Word<DensityMode>, 2> words{
        {{DensityMode::continuity, "continuity"}, {DensityMode::summation, "summation"}}};
};
template <>
struct Names<DtMode> {
    static constexpr std::array<Word<DtMode>, 2> words{{{DtMode::fixed, "fixed"}, {DtMode::adaptive, "adaptive"}}};
};
template <>
struct Names<Scheme> {
    static constexpr std::array<Word<Scheme>, 2> words{
        {{Scheme::coursework, "coursework"}, {Scheme::second_order, "second-order"}}};
};
template <>
struct Names<ColorField> {
    static constexpr std::array<Word<ColorField>, 3> words{
        {{ColorField::speed, "speed"}, {ColorField::density, "density"}, {ColorField::pressure, "pressure"}}};
};
template <>
struct Names<ColorMap> {
    static constexpr std::array<Word<ColorMap>, 4> words{{{ColorMap::viridis, "viridis"},
                                                           {ColorMap::inferno, "inferno"},
                                                           {ColorMap::coolwarm, "coolwarm"},
                                                           {ColorMap::grey, "grey"}}};
};
template <>
struct Names<Term> {
    static constexpr std::array<Word<Term>, 3> words{
        {{Term::pressure, "pressure"}, {Term::viscosity, "viscosity"}, {Term::gravity, "gravity"}}};
};
template <>
struct Names<Output> {
    static constexpr std::array<Word<Output>, 6> words{{{Output::energy, "energy"},
                                                         {Output::positions, "positions"},
                                                         {Output::energy_plot, "energy-plot"},
                                                         {Output::vtp, "vtp"},
                                                         {Output::frames, "frames"},
                                                         {Output::diagnostics, "diagnostics"}}};
};

template <typename Enum>
constexpr std::string_view to_string(Enum value) {
    for (const auto& entry : Names<Enum>::words) {
        if (entry.value == value) return entry.word;
    }
    return "?";
}

template <typename Enum>
std::optional<Enum> from_word(std::string_view word) {
    for (const auto& entry : Names<Enum>::words) {
        if (entry.word == word) return entry.value;
    }
    return std::nullopt;
}

/// Every word of Enum, for help texts and error messages: "clamp, approach or none" with
/// `last` = " or ", "pressure viscosity gravity" with `separator` = `last` = " ".
template <typename Enum>
std::string word_list(std::string_view last = " or ", std::string_view separator = ", ") {
    std::string list;
    const auto& words = Names<Enum>::words;
    for (std::size_t k = 0; k < words.size(); ++k) {
        if (k > 0) list += k + 1 == words.size() ? last : separator;
        list += words[k].word;
    }
    return list;
}

/// The words of the values in `set`, in the order of the enumeration.
template <typename Enum>
std::string words_of(EnumSet<Enum> set, std::string_view separator = " ") {
    std::string list;
    for (const auto& entry : Names<Enum>::words) {
        if (!set.has(entry.value)) continue;
        if (!list.empty()) list += separator;
        list += entry.word;
    }
    return list;
}

/// Every value of Enum: the set a scene has when it does not say.
template <typename Enum>
constexpr EnumSet<Enum> all_of() {
    EnumSet<Enum> set;
    for (const auto& entry : Names<Enum>::words) set.add(entry.value);
    return set;
}

/// The unit of a colour field, for colour bars (UTF-8): "m/s", "kg/m³", "Pa".
constexpr std::string_view unit_of(ColorField field) {
    switch (field) {
        case ColorField::speed:
            return "m/s";
        case ColorField::density:
            return "kg/m\u00b3";
        case ColorField::pressure:
            return "Pa";
    }
    return "?";
}

}  // namespace sph
