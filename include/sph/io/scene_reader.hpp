#pragma once
// The scene keys (the keys of a case file, and command-line options of the same names) and the
// Scene their words describe.

#include <filesystem>
#include <string>

#include "sph/data/scene.hpp"
#include "sph/io/options.hpp"

namespace sph {

/// Every scene key with its help and default.
const OptionTable& scene_keys();

/// The scene that `settings` describe. `file` is the case file they came from: it names the scene
/// when no `name` key does. Throws ConfigError naming where a malformed word came from and what
/// was expected; values that are well formed but impossible are validate_scene's to refuse.
Scene read_scene(const Settings& settings, const std::filesystem::path& file);

/// Where `key`'s value came from ("file:line" or "command line: --key"), or `file` when it was not
/// given (or when `key` is empty).
std::string origin_of(const Settings& settings, const std::string& key, const std::filesystem::path& file);

}  // namespace sph
