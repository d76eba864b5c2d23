#include "sph/io/case_lookup.hpp"

#include <algorithm>
#include <system_error>

#include "sph/io/config_error.hpp"

namespace sph {

const std::vector<std::string>& coursework_cases() {
    static const std::vector<std::string> names = {
        "dam-break", "block-drop", "droplet", "one-particle", "two-particles", "three-particles", "four-particles",
    };
    return names;
}

std::filesystem::path installed_share(const std::string& what) {
    std::error_code unreadable;
    const auto executable = std::filesystem::read_symlink("/proc/self/exe", unreadable);
    if (unreadable) return {};
    // SPH_DATADIR_FROM_BINDIR: the share folder seen from the bin folder ("../share").
    return (executable.parent_path() / SPH_DATADIR_FROM_BINDIR / "sph-vis" / what).lexically_normal();
}

std::vector<std::filesystem::path> case_search_path() {
    std::vector<std::filesystem::path> dirs;
    if (auto beside = installed_share("cases"); !beside.empty()) dirs.push_back(std::move(beside));
    for (const std::filesystem::path dir : {SPH_SOURCE_CASES_DIR, SPH_INSTALLED_CASES_DIR}) {
        if (std::find(dirs.begin(), dirs.end(), dir) == dirs.end()) dirs.push_back(dir);
    }
    return dirs;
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
        if (!std::filesystem::is_directory(dir)) continue;  // the folders that exist are the ones worth naming
        const auto candidate = dir / (name + ".ini");
        if (std::filesystem::is_regular_file(candidate)) return candidate;
        looked += (looked.empty() ? "" : ", ") + dir.string();
    }
    if (looked.empty()) looked = "no cases folder exists: neither beside this program nor in its source tree";
    throw ConfigError("--case " + name + ": no scene of that name (looked in " + looked + ")");
}

}  // namespace sph
