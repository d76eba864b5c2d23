// sph-study: the studies behind docs/stability.md and docs/accuracy.md. Each runs many short
// simulations in this process on one rank and writes tables and VTK charts.

#include <cstdio>
#include <sstream>
#include <filesystem>
#include <string>

#include <boost/program_options.hpp>

#include "sph/config.hpp"
#include "sph/render/headless_display.hpp"
#include "sph/visual_outputs.hpp"

namespace sph::study {
int stability_map(const std::string& case_name, double T, const std::filesystem::path& docs);
int accuracy_study(const std::filesystem::path& docs, const std::filesystem::path& data_dir);
}  // namespace sph::study

int main(int argc, char** argv) {
    namespace po = boost::program_options;
    po::options_description options("Usage: sph-study stability-map|accuracy [options]");
    // clang-format off
    options.add_options()
        ("help", "print this help")
        ("study", po::value<std::string>(), "stability-map or accuracy")
        ("case", po::value<std::string>()->default_value("dam-break"), "stability map: the scene")
        ("T", po::value<double>()->default_value(0.25), "stability map: simulated time per run [s]")
        ("docs", po::value<std::string>()->default_value(SPH_SOURCE_DIR "/docs"), "where the reports go")
        ("data", po::value<std::string>()->default_value(SPH_SOURCE_DIR "/tests/data"),
            "accuracy: the folder with martin_moyce_1952_surge_front.csv");
    // clang-format on
    po::positional_options_description positional;
    positional.add("study", 1);
    po::variables_map vm;
    try {
        po::store(po::command_line_parser(argc, argv).options(options).positional(positional).run(), vm);
        po::notify(vm);
    } catch (const po::error& error) {
        std::fprintf(stderr, "sph-study: %s\n", error.what());
        return 2;
    }
    if (vm.count("help") || !vm.count("study")) {
        std::printf("%s", (std::ostringstream() << options).str().c_str());
        return vm.count("help") ? 0 : 2;
    }
    const std::string study = vm["study"].as<std::string>();
    try {
        // The charts render like frames do: through OSMesa, the display, or a private Xvfb.
        const auto display = sph::render::HeadlessDisplay::prepare(1024, 768);
        if (study == "stability-map") {
            return sph::study::stability_map(vm["case"].as<std::string>(), vm["T"].as<double>(), vm["docs"].as<std::string>());
        }
        if (study == "accuracy") return sph::study::accuracy_study(vm["docs"].as<std::string>(), vm["data"].as<std::string>());
    } catch (const std::exception& error) {
        std::fprintf(stderr, "sph-study: %s\n", error.what());
        return 1;
    }
    std::fprintf(stderr, "sph-study: '%s' is not a study (expected stability-map or accuracy)\n", study.c_str());
    return 2;
}
