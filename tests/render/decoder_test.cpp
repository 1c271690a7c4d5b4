// Reading our MP4s back (render/decoder.h): the colour conversion's reference values, every frame
// of a clip in order within H.264's loss, and the decoded-frame renderer that composites use.
#include "render/decoder.h"

#include <gtest/gtest.h>

#include "render/clip.h"
#include "render/error.h"
#include "tests/render/media_support.h"

namespace gesturelab::render {
namespace {

using testing::TempDir;

// BT.601 limited range: the encoder's black, white and primaries map back to RGB.
TEST(DecoderTest, Yuv420ToRgbaReferenceValues) {
  struct Case {
    std::uint8_t y, cb, cr;
    std::array<int, 3> rgb;
  };
  // Y'CbCr of black, white, grey and the primaries (ITU-R BT.601, rounded).
  const Case cases[] = {{16, 128, 128, {0, 0, 0}},        {235, 128, 128, {255, 255, 255}},
                        {126, 128, 128, {128, 128, 128}}, {82, 90, 240, {255, 0, 0}},
                        {145, 54, 34, {0, 255, 0}},       {41, 240, 110, {0, 0, 255}}};
  for (const Case& c : cases) {
    // A 2x2 image: one chroma sample covers all four pixels.
    const std::uint8_t y[4] = {c.y, c.y, c.y, c.y};
    Image out;
    yuv420ToRgba(y, 2, &c.cb, 1, &c.cr, 1, 2, 2, out);
    ASSERT_EQ(out.rgba.size(), 16u);
    for (int p = 0; p < 4; ++p) {
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(out.rgba[static_cast<std::size_t>(p * 4 + ch)], c.rgb[ch], 2)
            << int(c.y) << "," << int(c.cb) << "," << int(c.cr) << " channel " << ch;
      EXPECT_EQ(out.rgba[static_cast<std::size_t>(p * 4 + 3)], 255);
    }
  }
}

TEST(DecoderTest, ReadsEveryFrameInOrder) {
  TempDir dir;
  const synth::Animation anim = testing::syntheticAnimation(33);
  ClipOptions o;
  o.encode.width = 160;
  o.encode.height = 120;
  const testing::Rgb red = {220, 40, 0};
  o.frame_renderer = testing::solidFactory({{&anim, red}});
  const std::string path = dir.file("clip.mp4");
  renderClip(anim, o, path);

  Mp4FrameReader reader(path);
  EXPECT_EQ(reader.width(), 160);
  EXPECT_EQ(reader.height(), 120);
  Image f;
  int k = 0;
  while (reader.next(f)) {
    ASSERT_EQ(f.width, 160);
    const std::uint8_t* px = testing::pixel(f, 80, 60);
    EXPECT_NEAR(px[0], red[0], 10) << "frame " << k;
    EXPECT_NEAR(px[2], k % 256, 10) << "frame " << k;  // the solid renderer's frame index
    ++k;
  }
  EXPECT_EQ(k, 33);
  EXPECT_FALSE(reader.next(f));

  // The renderer a composite uses: frames repeat or advance, never go back or past the end.
  const std::unique_ptr<FrameRenderer> r = makeDecodedFrameRenderer(path, 160, 120);
  Image a;
  for (std::size_t i : {0u, 0u, 5u, 32u, 32u}) {
    r->render(i, a);
    EXPECT_NEAR(testing::pixel(a, 80, 60)[2], static_cast<int>(i), 10) << i;
  }
  EXPECT_THROW(r->render(4, a), RenderError);
  EXPECT_THROW(makeDecodedFrameRenderer(path, 320, 240), RenderError);
  const std::unique_ptr<FrameRenderer> r2 = makeDecodedFrameRenderer(path, 160, 120);
  EXPECT_THROW(r2->render(33, a), RenderError);
  EXPECT_THROW(Mp4FrameReader(dir.file("missing.mp4")), RenderError);
}

}  // namespace
}  // namespace gesturelab::render
