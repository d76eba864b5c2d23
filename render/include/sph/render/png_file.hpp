#pragma once
// Images as PNG files, encoded on any thread (no VTK, no GL): the encoding is a large part of a
// frame's cost, so it runs beside the render thread on the cores the solver leaves idle.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace sph::render {

/// An 8-bit RGB image, rows from the top, held as a PNG's image data before compression: each row
/// is a filter byte (0, none) and its 3 * width bytes, so that the encoder compresses it as it is.
class RgbImage {
public:
    RgbImage() = default;
    /// width x height pixels whose bytes are all `fill`.
    RgbImage(int width, int height, std::uint8_t fill = 0);
    /// Makes it width x height, reusing its memory; the pixels are then undefined.
    void resize(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }
    /// Row y's 3 * width bytes.
    std::uint8_t* row(int y) { return bytes_.data() + static_cast<std::size_t>(y) * stride() + 1; }
    const std::uint8_t* row(int y) const { return bytes_.data() + static_cast<std::size_t>(y) * stride() + 1; }
    /// The 3 bytes of the pixel in column x of row y.
    std::uint8_t* pixel(int x, int y) { return row(y) + 3 * x; }
    const std::uint8_t* pixel(int x, int y) const { return row(y) + 3 * x; }
    /// The rows with their filter bytes: the PNG's image data.
    std::span<const std::uint8_t> filtered_rows() const { return bytes_; }

private:
    std::size_t stride() const { return 1 + 3 * static_cast<std::size_t>(width_); }
    int width_ = 0, height_ = 0;
    std::vector<std::uint8_t> bytes_;
};

/// The PNG file's bytes of `image`.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

/// Writes the PNG bytes `png` to `file` whole or not at all (through its partial path). Throws
/// std::runtime_error naming the file ("FILE: write failed: No space left on device").
void write_png(const std::vector<std::uint8_t>& png, const std::filesystem::path& file);

}  // namespace sph::render
