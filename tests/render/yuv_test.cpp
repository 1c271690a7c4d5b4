// RGBA -> YUV 4:2:0 (BT.601 limited range): exact values of the definition, agreement with
// swscale (what the encoder used before, and what the stream's colour tags describe), and the
// planes' layout with padded strides.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

extern "C" {
#include <libswscale/swscale.h>
}

#include "render/error.h"
#include "render/image.h"
#include "render/yuv.h"

namespace gesturelab::render {
namespace {

struct Planes {
  int w, h, y_stride, c_stride;
  std::vector<std::uint8_t> y, u, v;
  Planes(int width, int height, int pad = 0)
      : w(width),
        h(height),
        y_stride(width + pad),
        c_stride(width / 2 + pad),
        y(static_cast<std::size_t>(y_stride) * height, 0xEE),
        u(static_cast<std::size_t>(c_stride) * (height / 2), 0xEE),
        v(static_cast<std::size_t>(c_stride) * (height / 2), 0xEE) {}
  Yuv420Planes view() { return {y.data(), y_stride, u.data(), c_stride, v.data(), c_stride}; }
  int Y(int x, int yy) const { return y[static_cast<std::size_t>(yy) * y_stride + x]; }
  int U(int x, int yy) const { return u[static_cast<std::size_t>(yy) * c_stride + x]; }
  int V(int x, int yy) const { return v[static_cast<std::size_t>(yy) * c_stride + x]; }
};

Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image img{w, h, {}};
  for (int i = 0; i < w * h; ++i) img.rgba.insert(img.rgba.end(), {r, g, b, 255});
  return img;
}

Image noise(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  Image img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (auto& c : img.rgba) c = static_cast<std::uint8_t>(rng() & 0xff);
  return img;
}

// The definition in real arithmetic, rounded to nearest.
int refY(double r, double g, double b) {
  return static_cast<int>(std::floor(16 + (66 * r + 129 * g + 25 * b) / 256 + 0.5));
}
int refU(double r, double g, double b) {
  return static_cast<int>(std::floor(128 + (-38 * r - 74 * g + 112 * b) / 256 + 0.5));
}
int refV(double r, double g, double b) {
  return static_cast<int>(std::floor(128 + (112 * r - 94 * g - 18 * b) / 256 + 0.5));
}

TEST(YuvTest, PrimaryColoursHaveTheirBt601LimitedRangeValues) {
  struct Case {
    std::uint8_t r, g, b;
    int y, u, v;
  };
  for (const Case& c : {Case{0, 0, 0, 16, 128, 128}, Case{255, 255, 255, 235, 128, 128},
                        Case{255, 0, 0, 82, 90, 240}, Case{0, 255, 0, 144, 54, 34},
                        Case{0, 0, 255, 41, 240, 110}, Case{128, 128, 128, 126, 128, 128}}) {
    SCOPED_TRACE(testing::Message() << int(c.r) << "," << int(c.g) << "," << int(c.b));
    Planes p(4, 2);
    rgbaToYuv420(solid(4, 2, c.r, c.g, c.b), p.view());
    for (int x = 0; x < 4; ++x) EXPECT_EQ(p.Y(x, 1), c.y);
    EXPECT_EQ(p.U(1, 0), c.u);
    EXPECT_EQ(p.V(1, 0), c.v);
  }
}

TEST(YuvTest, MatchesTheDefinitionOnNoiseWithPaddedStrides) {
  const Image img = noise(34, 18, 7);
  Planes p(34, 18, 5);
  rgbaToYuv420(img, p.view());
  const auto px = [&](int x, int y, int c) {
    return img.rgba[(static_cast<std::size_t>(y) * 34 + x) * 4 + c];
  };
  for (int y = 0; y < 18; ++y) {
    for (int x = 0; x < 34; ++x)
      ASSERT_EQ(p.Y(x, y), refY(px(x, y, 0), px(x, y, 1), px(x, y, 2))) << x << "," << y;
    // The padding after each row is left alone.
    for (int x = 34; x < p.y_stride; ++x) ASSERT_EQ(p.Y(x, y), 0xEE);
  }
  for (int y = 0; y < 9; ++y) {
    for (int x = 0; x < 17; ++x) {
      double m[3] = {0, 0, 0};
      for (int c = 0; c < 3; ++c)
        m[c] = (px(2 * x, 2 * y, c) + px(2 * x + 1, 2 * y, c) + px(2 * x, 2 * y + 1, c) +
                px(2 * x + 1, 2 * y + 1, c)) /
               4.0;
      // The integer sum of four rounds like the mean, except exactly at a tie.
      EXPECT_NEAR(p.U(x, y), refU(m[0], m[1], m[2]), 1) << x << "," << y;
      EXPECT_NEAR(p.V(x, y), refV(m[0], m[1], m[2]), 1) << x << "," << y;
    }
    for (int x = 17; x < p.c_stride; ++x) ASSERT_EQ(p.U(x, y), 0xEE);
  }
}

// swscale (RGBA -> yuv420p, its defaults: BT.601, limited range) agrees within 1 on luma
// everywhere and on chroma wherever the colour is flat (its chroma filter differs at edges).
TEST(YuvTest, AgreesWithSwscale) {
  const int w = 64, h = 32;
  Image img = noise(w, h, 11);
  for (int y = 0; y < h; ++y) {  // the left half flat colours in 8x8 blocks
    for (int x = 0; x < w / 2; ++x) {
      std::uint8_t* q = &img.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      q[0] = static_cast<std::uint8_t>(40 * (x / 8) + 20);
      q[1] = static_cast<std::uint8_t>(60 * (y / 8) + 10);
      q[2] = static_cast<std::uint8_t>(200 - 30 * (x / 8));
    }
  }
  Planes ours(w, h);
  rgbaToYuv420(img, ours.view());
  Planes theirs(w, h);
  SwsContext* sws = sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, AV_PIX_FMT_YUV420P, SWS_BICUBIC,
                                   nullptr, nullptr, nullptr);
  ASSERT_NE(sws, nullptr);
  const std::uint8_t* src[1] = {img.rgba.data()};
  const int src_stride[1] = {w * 4};
  std::uint8_t* dst[3] = {theirs.y.data(), theirs.u.data(), theirs.v.data()};
  const int dst_stride[3] = {theirs.y_stride, theirs.c_stride, theirs.c_stride};
  sws_scale(sws, src, src_stride, 0, h, dst, dst_stride);
  sws_freeContext(sws);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ASSERT_NEAR(ours.Y(x, y), theirs.Y(x, y), 1) << x << "," << y;
  for (int y = 0; y < h / 2; ++y) {
    for (int x = 0; x < w / 4; ++x) {
      if (x % 4 == 0 || x % 4 == 3 || y % 4 == 0 || y % 4 == 3) continue;  // block edges
      EXPECT_NEAR(ours.U(x, y), theirs.U(x, y), 1) << x << "," << y;
      EXPECT_NEAR(ours.V(x, y), theirs.V(x, y), 1) << x << "," << y;
    }
  }
}

TEST(YuvTest, OddOrMismatchedSizesAreRenderErrors) {
  Planes p(4, 4);
  EXPECT_THROW(rgbaToYuv420(solid(3, 4, 1, 2, 3), p.view()), RenderError);
  EXPECT_THROW(rgbaToYuv420(solid(4, 3, 1, 2, 3), p.view()), RenderError);
  Image bad = solid(4, 4, 1, 2, 3);
  bad.rgba.pop_back();
  EXPECT_THROW(rgbaToYuv420(bad, p.view()), RenderError);
  EXPECT_THROW(rgbaToYuv420(Image{}, p.view()), RenderError);
}

}  // namespace
}  // namespace gesturelab::render
