#pragma once
// Frames as PNG files, encoded with libspng on any thread (no VTK, no GL): the encoding is most
// of a frame's cost, so it runs beside the render thread on the cores the solver leaves idle.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace sph::render {

/// An 8-bit RGB image, rows from the top, 3 bytes per pixel.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> pixels;
};

/// The PNG file's bytes of `image`.
std::vector<std::uint8_t> encode_png(const RgbImage& image);

/// Writes the PNG bytes `png` to `file` whole or not at all (through its partial path). Throws
/// std::runtime_error naming the file ("FILE: write failed: No space left on device").
void write_png(const std::vector<std::uint8_t>& png, const std::filesystem::path& file);

}  // namespace sph::render
