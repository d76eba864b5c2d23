#pragma once
// Rows of the GL colour buffer (RGBA) to rows of images (RGB), on the render thread.

#include <cstdint>

namespace sph::render {

/// Copies `width` RGBA pixels of `rgba` to RGB pixels at `rgb`, dropping the alpha byte.
using RowConversion = void (*)(const std::uint8_t* rgba, std::uint8_t* rgb, int width);

/// The fastest conversion this processor runs (SSSE3 where it has it, asked at run time).
RowConversion fastest_rgba_to_rgb();

}  // namespace sph::render
