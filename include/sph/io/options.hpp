#pragma once
// Command lines and case files as words: which keys were given, their words, and where each word
// came from. The implementation is the only code that sees Boost.Program_options; what the words
// mean is for the readers above (scene_reader, run_config, sph-study's options).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sph/io/config_error.hpp"

namespace sph {

/// One option of a table.
struct OptionSpec {
    enum Kind {
        flag,   ///< no value: given or not
        value,  ///< one word
        words,  ///< one or more words; repeatable, the words of every occurrence in order
    };
    std::string name;
    Kind kind = value;
    std::string value_name;  ///< what the value looks like in the help, e.g. "X Y"
    std::string help;
};

struct OptionTable {
    std::string title;
    std::vector<OptionSpec> options;
};

/// A word of a value and where it came from: "command line: --key" or "file:line".
struct Token {
    std::string text;
    std::string origin;
};

/// Every key that was given, with its words (empty for a flag).
using Settings = std::map<std::string, std::vector<Token>>;

/// Parses `args` against `tables`. Options are written out (`--key`, never abbreviated); a word
/// that is no option's value is refused unless `positional` names the option it fills (one word).
/// Throws ConfigError naming the option.
Settings parse_command_line(const std::vector<std::string>& args, const std::vector<OptionTable>& tables,
                            const std::string& positional = "");

/// Parses a case file: `key = value` lines, `#` starts a comment. Every key must be in `table`;
/// errors name the file and the line.
Settings parse_case_file(const std::filesystem::path& file, const OptionTable& table);

/// The help text of `tables`, one line or more per option.
std::string help_text(const std::vector<OptionTable>& tables);

}  // namespace sph
