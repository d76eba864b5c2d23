#pragma once
// A set of the values of an enumeration with few values, as a bit mask: which force terms a scene
// has, which outputs it writes.

#include <cstdint>
#include <initializer_list>

namespace sph {

template <typename Enum>
class EnumSet {
public:
    constexpr EnumSet() = default;
    constexpr EnumSet(std::initializer_list<Enum> values) {
        for (const Enum value : values) add(value);
    }
    constexpr bool has(Enum value) const { return (bits_ & bit(value)) != 0; }
    constexpr void add(Enum value) { bits_ |= bit(value); }
    constexpr bool empty() const { return bits_ == 0; }
    /// Bit k stands for the value k of the enumeration.
    constexpr std::uint32_t bits() const { return bits_; }
    friend constexpr bool operator==(EnumSet, EnumSet) = default;

private:
    static constexpr std::uint32_t bit(Enum value) { return std::uint32_t{1} << static_cast<unsigned>(value); }
    std::uint32_t bits_ = 0;
};

}  // namespace sph
