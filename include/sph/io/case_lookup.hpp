#pragma once
// Where the scene a command line names is found.

#include <filesystem>
#include <string>
#include <vector>

namespace sph {

/// The coursework's scenes, which also have selectors of their own: --ic-<name> is --case <name>.
const std::vector<std::string>& coursework_cases();

/// <prefix>/share/sph-vis/`what` of this executable when it is installed as <prefix>/bin/...: the
/// install's own layout, wherever the prefix was moved; empty when /proc/self/exe is unreadable.
std::filesystem::path installed_share(const std::string& what);

/// Where a case name is looked up, in order: the share folder beside this executable's (an
/// installed <prefix>/bin/sph-vis finds <prefix>/share/sph-vis/cases wherever the prefix is), the
/// source tree's cases/ and the share folder of the prefix the build was configured for.
std::vector<std::filesystem::path> case_search_path();

/// The case file of `name`: a path with an extension as given; otherwise cases/<name>.ini in the
/// search path (names may hold folders: "stiff/syrup"). Throws ConfigError when there is none.
std::filesystem::path find_case(const std::string& name);

}  // namespace sph
