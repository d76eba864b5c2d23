#include "sph/render/png_file.hpp"

#include <isa-l/crc.h>
#include <isa-l/igzip_lib.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <string_view>

#include "sph/io/files.hpp"

namespace sph::render {
namespace {

// The image data is compressed by ISA-L's igzip at its level 1, with no row filter. Measured on
// five frames of the block drop at 1024 x 1024 (medians of 5 encodings each): 0.7 ms and 48.1 kB a
// frame, against 5.5 ms and 43.4 kB with libspng at zlib level 2 (its fastest setting here), 4.5 ms
// for libdeflate's fastest useful level; the "up" filter made igzip's files 2 % smaller and took
// twice as long. The 401 frames of the block drop take 20.3 MB against libspng's 18.0 MB (+13 %).
// No PNG library takes another compressor, so the few fixed bytes around the image data
// (signature, IHDR, IDAT, IEND: the PNG specification, ISO/IEC 15948, sections 5 and 11) are
// written here; the tests read the files back through libpng.
constexpr std::uint32_t deflate_level = 1;

void put_u32(std::vector<std::uint8_t>& out, std::size_t at, std::uint32_t value) {
    for (int k = 0; k < 4; ++k) out[at + k] = static_cast<std::uint8_t>(value >> (24 - 8 * k));
}

void append_u32(std::vector<std::uint8_t>& out, std::uint32_t value) {
    out.resize(out.size() + 4);
    put_u32(out, out.size() - 4, value);
}

// A chunk is its data's length, a four-letter type, the data, and the CRC-32 of type and data;
// `type_at` is where its type starts in `out` and the data runs to the end.
void close_chunk(std::vector<std::uint8_t>& out, std::size_t type_at) {
    const std::size_t length = out.size() - type_at - 4;
    if (length > 0x7fffffffu) throw std::runtime_error("PNG encoding: image data over 2 GB");
    put_u32(out, type_at - 4, static_cast<std::uint32_t>(length));
    append_u32(out, crc32_gzip_refl(0, out.data() + type_at, out.size() - type_at));
}

std::size_t open_chunk(std::vector<std::uint8_t>& out, std::string_view type) {
    out.resize(out.size() + 4);  // the length, known when the chunk closes
    const std::size_t type_at = out.size();
    out.insert(out.end(), type.begin(), type.end());
    return type_at;
}

}  // namespace

RgbImage::RgbImage(int width, int height, std::uint8_t fill) {
    resize(width, height);
    for (int y = 0; y < height; ++y) std::fill_n(row(y), 3 * static_cast<std::size_t>(width), fill);
}

void RgbImage::resize(int width, int height) {
    width_ = std::max(width, 0);
    height_ = std::max(height, 0);
    bytes_.resize(stride() * static_cast<std::size_t>(height_));
    for (int y = 0; y < height_; ++y) row(y)[-1] = 0;  // no filter
}

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
    if (image.width() <= 0 || image.height() <= 0) throw std::runtime_error("PNG encoding: an empty image");
    // Built in a buffer kept by the thread: a fresh one of a few hundred kB per frame cost its
    // page faults every time. The file's bytes are then copied out of it.
    thread_local std::vector<std::uint8_t> png;
    png.assign({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'});
    std::size_t chunk = open_chunk(png, "IHDR");
    append_u32(png, static_cast<std::uint32_t>(image.width()));
    append_u32(png, static_cast<std::uint32_t>(image.height()));
    png.insert(png.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive filtering, no interlace
    close_chunk(png, chunk);

    chunk = open_chunk(png, "IDAT");
    const std::span<const std::uint8_t> rows = image.filtered_rows();
    // Per thread, because encoders run side by side: the level's hash tables.
    thread_local std::vector<std::uint8_t> level_buffer(ISAL_DEF_LVL1_DEFAULT);
    isal_zstream stream;
    isal_deflate_init(&stream);
    stream.level = deflate_level;
    stream.level_buf = level_buffer.data();
    stream.level_buf_size = static_cast<std::uint32_t>(level_buffer.size());
    stream.gzip_flag = IGZIP_ZLIB;  // PNG's image data is one zlib stream
    stream.end_of_stream = 1;
    stream.next_in = const_cast<std::uint8_t*>(rows.data());  // igzip only reads it
    if (rows.size() > 0xffffffffu) throw std::runtime_error("PNG encoding: an image of over 4 GB");
    stream.avail_in = static_cast<std::uint32_t>(rows.size());
    png.resize(std::max(png.capacity(), png.size() + rows.size() / 8 + 1024));
    while (stream.internal_state.state != ZSTATE_END) {
        const std::size_t written = chunk + 4 + stream.total_out;
        if (png.size() - written < 1024) png.resize(2 * png.size());
        stream.next_out = png.data() + written;
        stream.avail_out = static_cast<std::uint32_t>(std::min<std::size_t>(png.size() - written, 1u << 30));
        if (const int code = isal_deflate(&stream); code != COMP_OK) {
            throw std::runtime_error("PNG encoding: igzip failed with code " + std::to_string(code));
        }
    }
    png.resize(chunk + 4 + stream.total_out);
    close_chunk(png, chunk);
    close_chunk(png, open_chunk(png, "IEND"));
    return {png.begin(), png.end()};
}

void write_png(const std::vector<std::uint8_t>& png, const std::filesystem::path& file) {
    write_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace sph::render
