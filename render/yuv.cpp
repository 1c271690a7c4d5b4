#include "render/yuv.h"

#include <bit>
#include <cstddef>
#include <cstring>
#include <string>

#include "render/error.h"

namespace gesturelab::render {

void rgbaToYuv420(const Image& src, const Yuv420Planes& dst) {
  const int w = src.width, h = src.height;
  if (w <= 0 || h <= 0 || w % 2 != 0 || h % 2 != 0 ||
      src.rgba.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4) {
    throw RenderError("YUV 4:2:0 conversion",
                      "cannot convert a " + std::to_string(w) + "x" + std::to_string(h) +
                          " image to YUV 4:2:0: the size must be even and match its pixels");
  }
  // Fixed point, 8 fractional bits; + 128 (or + 512 for a sum of four) rounds to nearest, and
  // >> of a negative int is a floor in C++20, so the rounding is the same on both sides of 0.
  // Pixels are read as little-endian 32-bit words (R in the low byte): loops over words, luma
  // and chroma apart, that the compiler vectorises.
  const auto word = [](const std::uint8_t* q) {
    std::uint32_t v;
    std::memcpy(&v, q, 4);
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    return v;
  };
  for (int row = 0; row < h; ++row) {
    const std::uint8_t* p = src.rgba.data() + static_cast<std::size_t>(row) * w * 4;
    std::uint8_t* y = dst.y + static_cast<std::ptrdiff_t>(row) * dst.y_stride;
    for (int x = 0; x < w; ++x) {
      const std::uint32_t c = word(p + 4 * x);
      const int r = static_cast<int>(c & 0xff), g = static_cast<int>((c >> 8) & 0xff),
                b = static_cast<int>((c >> 16) & 0xff);
      y[x] = static_cast<std::uint8_t>(((66 * r + 129 * g + 25 * b + 128) >> 8) + 16);
    }
  }
  for (int row = 0; row < h; row += 2) {
    const std::uint8_t* p0 = src.rgba.data() + static_cast<std::size_t>(row) * w * 4;
    const std::uint8_t* p1 = p0 + static_cast<std::size_t>(w) * 4;
    std::uint8_t* u = dst.u + static_cast<std::ptrdiff_t>(row / 2) * dst.u_stride;
    std::uint8_t* v = dst.v + static_cast<std::ptrdiff_t>(row / 2) * dst.v_stride;
    for (int x = 0; x < w / 2; ++x) {
      const std::uint32_t a0 = word(p0 + 8 * x), a1 = word(p0 + 8 * x + 4);
      const std::uint32_t b0 = word(p1 + 8 * x), b1 = word(p1 + 8 * x + 4);
      const auto channel = [&](int shift) {
        return static_cast<int>(((a0 >> shift) & 0xff) + ((a1 >> shift) & 0xff) +
                                ((b0 >> shift) & 0xff) + ((b1 >> shift) & 0xff));
      };
      const int r = channel(0), g = channel(8), b = channel(16);
      u[x] = static_cast<std::uint8_t>(((-38 * r - 74 * g + 112 * b + 512) >> 10) + 128);
      v[x] = static_cast<std::uint8_t>(((112 * r - 94 * g - 18 * b + 512) >> 10) + 128);
    }
  }
}

}  // namespace gesturelab::render
