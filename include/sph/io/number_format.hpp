#pragma once

#include <string>

namespace sph {

/// Appends the shortest text that reads back as the same double ("0.0002", not
/// "0.00020000000000000001"): every file keeps the exact value (model.md asks for round-trip text) in
/// as few characters as that allows, so a person can read it and a file is smaller.
void append_number(std::string& out, double value);

/// The same text as a string, for messages and keys.
std::string shortest_number(double value);

}  // namespace sph
