// Text that crosses into JSON, fonts and shells: valid UTF-8 kept, anything else replaced; shell
// words that survive pasting.
#include <gtest/gtest.h>

#include "sph/io/text.hpp"

namespace sph {
namespace {

TEST(Text, ValidUtf8IsKeptAndEveryOtherByteReplaced) {
    EXPECT_EQ(valid_utf8("dam-break"), "dam-break");
    EXPECT_EQ(valid_utf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8c\x8a"), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x8c\x8a");
    const std::string replacement = "\xef\xbf\xbd";
    EXPECT_EQ(valid_utf8("caf\xe9"), "caf" + replacement);                           // Latin-1
    EXPECT_EQ(valid_utf8("\xc0\xaf"), replacement + replacement);                    // overlong '/'
    EXPECT_EQ(valid_utf8("\xed\xa0\x80"), replacement + replacement + replacement);  // a surrogate
    EXPECT_EQ(valid_utf8("\xe2\x82"), replacement + replacement);                    // cut short
    EXPECT_EQ(valid_utf8(std::string("a\0b", 3)), std::string("a\0b", 3));
}

TEST(Text, ShellWordsAreQuotedOnlyWhenTheyNeedIt) {
    EXPECT_EQ(shell_quoted("-framerate"), "-framerate");
    EXPECT_EQ(shell_quoted("/tmp/out/movie.mp4"), "/tmp/out/movie.mp4");
    EXPECT_EQ(shell_quoted("frame_%06d.png"), "'frame_%06d.png'");
    EXPECT_EQ(shell_quoted("it's"), "'it'\\''s'");
    EXPECT_EQ(shell_quoted("$(rm -rf x)"), "'$(rm -rf x)'");
    EXPECT_EQ(shell_quoted(""), "''");
}

}  // namespace
}  // namespace sph
