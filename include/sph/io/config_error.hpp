#pragma once

#include <stdexcept>

namespace sph {

/// A bad option, case file or value: the message is one line meant for the user, naming the
/// option, or the file, line and key, and what was expected.
class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace sph
