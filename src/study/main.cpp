// sph-study: the studies behind docs/stability.md and docs/accuracy.md. Each runs many short
// simulations in this process on one rank and writes tables and VTK charts.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sph/data/names.hpp"
#include "sph/io/case_lookup.hpp"
#include "sph/io/options.hpp"

namespace sph::study {
int stability_map(const std::string& case_name, const std::string& model, double T, const std::filesystem::path& docs);
void write_stability_pages(const std::filesystem::path& docs);
int accuracy_study(const std::filesystem::path& docs, const std::filesystem::path& data_dir);
}  // namespace sph::study

namespace {

namespace fs = std::filesystem;

// The source tree's docs/, the tracked reports that --docs rewrites.
const fs::path source_docs = fs::path(SPH_SOURCE_DIR) / "docs";

// The measured data: installed beside the executable (<prefix>/share/sph-vis/data for
// <prefix>/bin/sph-study), else the source tree's tests/data.
fs::path default_data_dir() {
    if (const fs::path installed = sph::installed_share("data"); !installed.empty() && fs::is_directory(installed)) {
        return installed;
    }
    return fs::path(SPH_SOURCE_DIR) / "tests" / "data";
}

// What sph-study is asked to do: which study, and where its files come from and go.
struct StudyConfig {
    std::string study;                    ///< "stability-map", "stability-pages" or "accuracy"; empty: none given
    std::string case_name = "dam-break";  ///< stability map: the scene
    std::string model = "coursework";     ///< stability map: the model
    double T = 0.25;                      ///< stability map: simulated time per run [s]
    std::filesystem::path reports = "output/study";  ///< where the pages, tables and plots go
    std::filesystem::path data = default_data_dir();   ///< measured data
    bool help = false;
};

const sph::OptionTable study_options{
    "Usage: sph-study stability-map|stability-pages|accuracy [options]",
    {{"help", sph::OptionSpec::flag, "", "print this help"},
     {"study", sph::OptionSpec::value, "NAME",
      "stability-map, stability-pages (docs/stability.md redrawn from the maps' CSV files) or accuracy"},
     {"case", sph::OptionSpec::value, "NAME", "stability map: the scene (dam-break)"},
     {"model", sph::OptionSpec::value, "MODEL", "stability map: coursework or consistent (coursework)"},
     {"T", sph::OptionSpec::value, "SECONDS", "stability map: simulated time per run (0.25)"},
     {"output", sph::OptionSpec::value, "DIR", "where the reports go (output/study)"},
     {"docs", sph::OptionSpec::flag, "", "rewrite the tracked reports in the source tree's docs/ instead"},
     {"data", sph::OptionSpec::value, "DIR",
      "accuracy: the folder with martin_moyce_1952_surge_front.csv and _column_height.csv (the installed one, else "
      "the source tree's "
      "tests/data/)"}}};

StudyConfig load_study_config(const std::vector<std::string>& args) {
    const sph::Settings settings = sph::parse_command_line(args, {study_options}, "study");
    StudyConfig config;
    const auto given = [&](const char* key) { return settings.count(key) > 0; };
    // A flag has no words: only whether it was given.
    const auto word = [&](const char* key) -> const sph::Token* {
        const auto it = settings.find(key);
        return it == settings.end() || it->second.empty() ? nullptr : &it->second.front();
    };
    config.help = given("help");
    if (const auto* study = word("study")) config.study = study->text;
    if (!config.study.empty() && config.study != "stability-map" && config.study != "stability-pages" &&
        config.study != "accuracy") {
        throw sph::ConfigError("'" + config.study + "' is not a study (expected stability-map, stability-pages or accuracy)");
    }
    if (const auto* name = word("case")) config.case_name = name->text;
    if (const auto* model = word("model")) {
        if (!sph::from_word<sph::Model>(model->text)) {
            throw sph::ConfigError(model->origin + ": '" + model->text + "' is not a model (expected " +
                                   sph::word_list<sph::Model>() + ")");
        }
        config.model = model->text;
    }
    if (const auto* T = word("T")) {
        std::size_t used = 0;
        try {
            config.T = std::stod(T->text, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != T->text.size() || !(config.T > 0)) {
            throw sph::ConfigError(T->origin + ": '" + T->text + "' is not a time > 0 [s]");
        }
    }
    if (const auto* output = word("output")) config.reports = output->text;
    if (given("docs")) {
        if (given("output")) throw sph::ConfigError("--docs and --output: give one of them");
        if (!fs::is_directory(source_docs)) {
            throw sph::ConfigError("--docs: " + source_docs.string() + " (the source tree this was built from) is not here");
        }
        config.reports = source_docs;
    }
    if (const auto* data = word("data")) config.data = data->text;
    return config;
}

}  // namespace

int main(int argc, char** argv) {
    StudyConfig config;
    try {
        config = load_study_config(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const sph::ConfigError& error) {
        std::fprintf(stderr, "sph-study: %s\n", error.what());
        return 2;
    }
    if (config.help || config.study.empty()) {
        std::fputs(sph::help_text({study_options}).c_str(), stdout);
        return config.help ? 0 : 2;
    }
    try {
        fs::create_directories(config.reports);
        if (config.study == "stability-map") {
            return sph::study::stability_map(config.case_name, config.model, config.T, config.reports);
        }
        if (config.study == "stability-pages") {
            sph::study::write_stability_pages(config.reports);
            return 0;
        }
        return sph::study::accuracy_study(config.reports, config.data);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "sph-study: %s\n", error.what());
        return 1;
    }
}
