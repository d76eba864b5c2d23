#pragma once

#include <string>
#include <string_view>

namespace sph {

/// `text` as valid UTF-8: each byte that starts no well-formed sequence becomes U+FFFD. Names and
/// paths come from the user, in any encoding; JSON and the fonts of the frames need UTF-8.
std::string valid_utf8(std::string_view text);

/// `word` as one word of a POSIX shell command: as it is when it holds only characters the shell
/// reads literally, else in single quotes (a quote inside as '\''), so that a printed command can
/// be pasted whatever the path.
std::string shell_quoted(std::string_view word);

}  // namespace sph
