#include "sph/io/case_lookup.hpp"

#include "sph/io/config_error.hpp"

namespace sph {

const std::vector<std::string>& coursework_cases() {
    static const std::vector<std::string> names = {
        "dam-break", "block-drop", "droplet", "one-particle", "two-particles", "three-particles", "four-particles",
    };
    return names;
}

std::vector<std::filesystem::path> case_search_path() {
    return {SPH_SOURCE_CASES_DIR, SPH_INSTALLED_CASES_DIR};
}

std::filesystem::path find_case(const std::string& name) {
    const std::filesystem::path given(name);
    if (given.has_extension()) {
        if (std::filesystem::is_regular_file(given)) return given;
        throw ConfigError("--case " + name + ": no such file");
    }
    if (name.find('/') != std::string::npos && std::filesystem::is_regular_file(given)) return given;
    std::string looked;
    for (const auto& dir : case_search_path()) {
        const auto candidate = dir / (name + ".ini");
        if (std::filesystem::is_regular_file(candidate)) return candidate;
        looked += (looked.empty() ? "" : ", ") + dir.string();
    }
    throw ConfigError("--case " + name + ": no scene of that name (looked in " + looked + ")");
}

}  // namespace sph
