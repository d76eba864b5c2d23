#pragma once

#include <string>

namespace sph {

/// Appends `value` with 17 significant digits, the shortest width that always round-trips a double
/// (model.md's file formats), in the "general" notation of printf's %.17g.
void append_number(std::string& out, double value);

/// The shortest text that reads back as the same double ("0.01", not "0.01000000000000000021"):
/// for messages and keys that people read and that must still compare exactly.
std::string shortest_number(double value);

}  // namespace sph
