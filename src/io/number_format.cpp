#include "sph/io/number_format.hpp"

#include <charconv>

namespace sph {

void append_number(std::string& out, double value) {
    char buffer[32];
    // The "general" notation, as printf's %g chooses it: fixed for 1e-4 <= |value| < 1e6 ("0.0002",
    // not "2e-04"), which is what a person reads most easily.
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general).ptr;
    out.append(buffer, end);
}

std::string shortest_number(double value) {
    std::string text;
    append_number(text, value);
    return text;
}

}  // namespace sph
