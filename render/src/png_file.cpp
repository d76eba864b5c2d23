#include "sph/render/png_file.hpp"

#include <spng.h>
#include <zlib.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "sph/io/files.hpp"

namespace sph::render {
namespace {

// Chosen by measurement on a frame of the block drop at 1024 x 1024 (best of 9 encodings of
// frame 200): zlib level 2 with no row filter encodes in 4.5-4.8 ms and 48 kB; level 6 takes
// 10 ms (33 kB), the adaptive filters 28 ms, smaller windows or memLevel 9 are slower, and
// level 1 is slower than 2 on these mostly flat frames. Over the 401 frames of the block drop the
// files are 44.6 kB on average against vtkPNGWriter's 32.5 kB (+37 %); read back, encoded and
// written, a frame takes 6-8 ms of the run against vtkPNGWriter's 25.5 ms.
constexpr int compression_level = 2;
constexpr int row_filter = SPNG_FILTER_CHOICE_NONE;

struct ContextDeleter {
    void operator()(spng_ctx* context) const { spng_ctx_free(context); }
};

void check(int code, const char* what) {
    if (code != 0) throw std::runtime_error(std::string("PNG encoding (") + what + "): " + spng_strerror(code));
}

}  // namespace

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
    std::unique_ptr<spng_ctx, ContextDeleter> context(spng_ctx_new(SPNG_CTX_ENCODER));
    if (!context) throw std::runtime_error("PNG encoding: out of memory");
    spng_ctx* png = context.get();
    check(spng_set_option(png, SPNG_ENCODE_TO_BUFFER, 1), "buffer");
    check(spng_set_option(png, SPNG_IMG_COMPRESSION_LEVEL, compression_level), "level");
    check(spng_set_option(png, SPNG_FILTER_CHOICE, row_filter), "filter");
    spng_ihdr header{};
    header.width = static_cast<std::uint32_t>(image.width);
    header.height = static_cast<std::uint32_t>(image.height);
    header.bit_depth = 8;
    header.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
    check(spng_set_ihdr(png, &header), "header");
    check(spng_encode_image(png, image.pixels.data(), image.pixels.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE),
          "image");
    std::size_t length = 0;
    int error = 0;
    void* bytes = spng_get_png_buffer(png, &length, &error);
    check(error, "buffer");
    const std::unique_ptr<void, decltype(&std::free)> owned(bytes, &std::free);
    const auto* first = static_cast<const std::uint8_t*>(bytes);
    return {first, first + length};
}

void write_png(const std::vector<std::uint8_t>& png, const std::filesystem::path& file) {
    write_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace sph::render
