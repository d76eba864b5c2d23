// The only translation unit that uses Boost.Program_options: it turns command lines and case files
// into words with their origins. Command line and case files share one set of option names, so
// `--T 0.5` on the command line can override `T = 2` in the file.

#include "sph/io/options.hpp"

#include <boost/program_options.hpp>

#include <fstream>
#include <sstream>

namespace po = boost::program_options;

namespace sph {
namespace {

po::options_description describe(const OptionTable& table, unsigned line_length = 100) {
    po::options_description description(table.title, line_length, line_length / 2);
    for (const OptionSpec& option : table.options) {
        const char* help = option.help.c_str();
        switch (option.kind) {
            case OptionSpec::flag:
                description.add_options()(option.name.c_str(), help);
                break;
            case OptionSpec::value:
                description.add_options()(option.name.c_str(),
                                          po::value<std::string>()->value_name(option.value_name), help);
                break;
            case OptionSpec::words:
                description.add_options()(
                    option.name.c_str(),
                    po::value<std::vector<std::string>>()->multitoken()->value_name(option.value_name), help);
                break;
        }
    }
    return description;
}

const OptionSpec* find_option(const OptionTable& table, const std::string& name) {
    for (const OptionSpec& option : table.options) {
        if (option.name == name) return &option;
    }
    return nullptr;
}

const OptionSpec* find_option(const std::vector<OptionTable>& tables, const std::string& name) {
    for (const OptionTable& table : tables) {
        if (const OptionSpec* option = find_option(table, name)) return option;
    }
    return nullptr;
}

std::string strip_dashes(std::string name) {
    while (!name.empty() && name.front() == '-') name.erase(name.begin());
    return name;
}

// Boost's message for a problem with one option, as one line that names the option.
[[noreturn]] void rethrow(const po::error& error, const std::string& origin, bool in_file) {
    std::string key;
    if (const auto* with_name = dynamic_cast<const po::error_with_option_name*>(&error)) {
        key = strip_dashes(with_name->get_option_name());
    }
    if (dynamic_cast<const po::unknown_option*>(&error)) {
        throw ConfigError(origin + ": unknown " + (in_file ? "key '" : "option '--") + key + "'");
    }
    throw ConfigError(origin + ": " + error.what());
}

// Adds an option's words to `settings`. A value given twice is refused: the second would silently
// replace the first.
void add_words(Settings& settings, const OptionSpec& option, const std::vector<std::string>& values,
               const std::string& origin) {
    const bool seen = settings.count(option.name) > 0;
    if (seen && option.kind != OptionSpec::words) {
        throw ConfigError(origin + ": " + (option.kind == OptionSpec::flag ? "option" : "key '" + option.name + "'") +
                          " given more than once");
    }
    auto& tokens = settings[option.name];
    if (option.kind == OptionSpec::value) {
        tokens.push_back({values.empty() ? "" : values.front(), origin});
        return;
    }
    // A file gives "0.5 0.5" as one value, a command line as two: split both into words.
    for (const std::string& value : values) {
        std::istringstream words(value);
        for (std::string word; words >> word;) tokens.push_back({word, origin});
    }
}

}  // namespace

Settings parse_command_line(const std::vector<std::string>& args, const std::vector<OptionTable>& tables,
                            const std::string& positional) {
    po::options_description all;
    for (const OptionTable& table : tables) all.add(describe(table));
    po::positional_options_description positions;
    if (!positional.empty()) positions.add(positional.c_str(), 1);
    // No guessing of abbreviated options (--m must not silently mean --mu), no short options.
    const int style = po::command_line_style::unix_style & ~po::command_line_style::allow_guessing &
                      ~po::command_line_style::allow_short;
    po::parsed_options parsed(&all);
    try {
        po::command_line_parser parser(args);
        parser.options(all).style(style);
        // Without a positional option Boost keeps loose words aside for us to refuse by name.
        if (!positional.empty()) parser.positional(positions);
        parsed = parser.run();
    } catch (const po::error& error) {
        rethrow(error, "command line", false);
    }
    Settings settings;
    for (const po::option& given : parsed.options) {
        const OptionSpec* option = find_option(tables, given.string_key);
        if (option == nullptr) {
            const std::string word = given.original_tokens.empty() ? given.string_key : given.original_tokens.front();
            throw ConfigError("command line: unexpected word '" + word + "' (options are written --key value)");
        }
        add_words(settings, *option, given.value, "command line: --" + option->name);
    }
    return settings;
}

Settings parse_case_file(const std::filesystem::path& file, const OptionTable& table) {
    std::ifstream in(file);
    if (!in) throw ConfigError(file.string() + ": cannot be read");
    const po::options_description description = describe(table);
    Settings settings;
    // Line by line, so that every key and every error knows its line.
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        const std::string origin = file.string() + ":" + std::to_string(number);
        const auto start = line.find_first_not_of(" \t");
        if (start != std::string::npos && line[start] == '[') {
            throw ConfigError(origin + ": sections are not part of a scene file (expected key = value)");
        }
        std::istringstream text(line);
        po::parsed_options parsed(&description);
        try {
            parsed = po::parse_config_file(text, description, /*allow_unregistered=*/false);
        } catch (const po::error& error) {
            rethrow(error, origin, true);
        }
        for (const po::option& given : parsed.options) {
            add_words(settings, *find_option(table, given.string_key), given.value, origin);
        }
    }
    return settings;
}

std::string help_text(const std::vector<OptionTable>& tables) {
    std::ostringstream text;
    for (const OptionTable& table : tables) text << describe(table) << '\n';
    return text.str();
}

}  // namespace sph
