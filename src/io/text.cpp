#include "sph/io/text.hpp"

namespace sph {

std::string valid_utf8(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    std::size_t i = 0;
    while (i < text.size()) {
        const auto lead = static_cast<unsigned char>(text[i]);
        // The length a lead byte announces, and the smallest code point it may carry (RFC 3629:
        // no overlong forms, no surrogates, nothing above U+10FFFF).
        std::size_t length = 0;
        char32_t code = 0, least = 0;
        if (lead < 0x80) {
            length = 1;
            code = lead;
        } else if ((lead & 0xe0) == 0xc0) {
            length = 2;
            code = lead & 0x1f;
            least = 0x80;
        } else if ((lead & 0xf0) == 0xe0) {
            length = 3;
            code = lead & 0x0f;
            least = 0x800;
        } else if ((lead & 0xf8) == 0xf0) {
            length = 4;
            code = lead & 0x07;
            least = 0x10000;
        }
        bool well_formed = length > 0 && i + length <= text.size();
        for (std::size_t k = 1; well_formed && k < length; ++k) {
            const auto next = static_cast<unsigned char>(text[i + k]);
            well_formed = (next & 0xc0) == 0x80;
            code = (code << 6) | (next & 0x3f);
        }
        well_formed = well_formed && code >= least && code <= 0x10ffff && !(code >= 0xd800 && code <= 0xdfff);
        if (well_formed) {
            out.append(text.substr(i, length));
            i += length;
        } else {
            out += "\xef\xbf\xbd";
            ++i;
        }
    }
    return out;
}

std::string shell_quoted(std::string_view word) {
    const bool literal = !word.empty() && word.find_first_not_of(
                                              "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_./:=+-,@") == std::string_view::npos;
    if (literal) return std::string(word);
    std::string quoted = "'";
    for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

}  // namespace sph
