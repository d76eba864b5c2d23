#include "pixel_rows.hpp"

#ifdef __x86_64__
#include <tmmintrin.h>
#endif

namespace sph::render {
namespace {

// The frame is read as RGBA, the colour buffer's own layout, which Mesa copies as it is; read as
// RGB, Mesa converted every pixel through its general path (read back, converted and flipped:
// 29.4M instructions a frame of 1024 x 1024 as RGB, 19.6M as RGBA with the SSSE3 row below).
void rgba_to_rgb(const std::uint8_t* rgba, std::uint8_t* rgb, int width) {
    for (int x = 0; x < width; ++x, rgba += 4, rgb += 3) {
        rgb[0] = rgba[0];
        rgb[1] = rgba[1];
        rgb[2] = rgba[2];
    }
}

#ifdef __x86_64__
// The same, 16 pixels at a time: each 16-byte load of 4 pixels packs into 12 bytes, and four of
// them make three 16-byte stores.
__attribute__((target("ssse3"))) void rgba_to_rgb_ssse3(const std::uint8_t* rgba, std::uint8_t* rgb, int width) {
    const __m128i pack = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    int x = 0;
    for (; x + 16 <= width; x += 16, rgba += 64, rgb += 48) {
        // (no lambda here: it would not inherit this function's target)
        const __m128i a = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rgba)), pack);
        const __m128i b = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rgba + 16)), pack);
        const __m128i c = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rgba + 32)), pack);
        const __m128i d = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(rgba + 48)), pack);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rgb), _mm_or_si128(a, _mm_slli_si128(b, 12)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rgb + 16),
                         _mm_or_si128(_mm_srli_si128(b, 4), _mm_slli_si128(c, 8)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rgb + 32),
                         _mm_or_si128(_mm_srli_si128(c, 8), _mm_slli_si128(d, 4)));
    }
    rgba_to_rgb(rgba, rgb, width - x);
}
#endif

}  // namespace

// SSSE3: every x86-64 processor since 2006, asked at run time because the portable build may not
// assume it.
RowConversion fastest_rgba_to_rgb() {
#ifdef __x86_64__
    if (__builtin_cpu_supports("ssse3")) return rgba_to_rgb_ssse3;
#endif
    return rgba_to_rgb;
}

}  // namespace sph::render
