// sph-study: the studies behind docs/stability.md and docs/accuracy.md. Each runs many short
// simulations in this process on one rank and writes tables and VTK charts.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/config.hpp"
#include "sph/render/headless_display.hpp"

namespace sph::study {
int stability_map(const std::string& case_name, double T, const std::filesystem::path& docs);
int accuracy_study(const std::filesystem::path& docs, const std::filesystem::path& data_dir);
}  // namespace sph::study

int main(int argc, char** argv) {
    sph::StudyConfig config;
    try {
        config = sph::load_study_config(std::vector<std::string>(argv + 1, argv + argc), SPH_SOURCE_DIR);
    } catch (const sph::ConfigError& error) {
        std::fprintf(stderr, "sph-study: %s\n", error.what());
        return 2;
    }
    if (config.help || config.study.empty()) {
        std::fputs(config.help_text.c_str(), stdout);
        return config.help ? 0 : 2;
    }
    try {
        // The charts render like frames do: through OSMesa, the display, or a private Xvfb.
        const auto display = sph::render::HeadlessDisplay::prepare(1024, 768);
        if (config.study == "stability-map") return sph::study::stability_map(config.case_name, config.T, config.docs);
        return sph::study::accuracy_study(config.docs, config.data);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "sph-study: %s\n", error.what());
        return 1;
    }
}
