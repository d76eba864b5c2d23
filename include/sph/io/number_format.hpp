#pragma once

#include <string>

namespace sph {

/// Appends `value` with 17 significant digits, the shortest width that always round-trips a double
/// (model.md's file formats), in the "general" notation of printf's %.17g.
void append_number(std::string& out, double value);

}  // namespace sph
