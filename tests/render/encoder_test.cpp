// The MP4 writer, checked by decoding its files back independently (libavformat/libavcodec,
// the MP4 box list, ffprobe), and its refusals.
#include "render/encoder.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/render/media_support.h"

namespace gesturelab::render {
namespace {

using testing::TempDir;

constexpr int kW = 320, kH = 240, kFrames = 38;  // 1.52 s at 25 fps

// Encodes kFrames gradient frames (and, with audio, a 16 kHz tone of the same duration).
void encodeGradient(const std::string& path, bool with_audio, EncodeOptions o = {}) {
  o.width = kW;
  o.height = kH;
  Mp4Writer w(path, o, with_audio);
  if (with_audio) w.writeAudio(testing::tone(kFrames / 25.0), 16000);
  for (int k = 0; k < kFrames; ++k) w.writeVideoFrame(testing::gradientFrame(kW, kH, k));
  EXPECT_EQ(w.framesWritten(), kFrames);
  w.finish();
}

double meanAbsDiff(const Image& a, const Image& b) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4, ++n) {
    for (int c = 0; c < 3; ++c) sum += std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c]));
  }
  return sum / (3.0 * n);
}

TEST(EncoderTest, RoundTripHasTheRightStreamsTimestampsAndDurations) {
  TempDir dir;
  const std::string path = dir.file("clip.mp4");
  encodeGradient(path, true);
  testing::expectWellFormedMp4(path, kW, kH, kFrames, 25, kFrames / 25.0);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.mp4"});  // no temporary left
}

TEST(EncoderTest, DecodedFramesAreTheInputFramesInOrder) {
  TempDir dir;
  const std::string path = dir.file("clip.mp4");
  encodeGradient(path, false);
  int seen = 0;
  testing::probeMedia(path, [&](int k, const Image& img) {
    ++seen;
    const double own = meanAbsDiff(img, testing::gradientFrame(kW, kH, k));
    EXPECT_LT(own, 6.0) << "frame " << k;
    if (k + 1 < kFrames) {
      EXPECT_LT(own, meanAbsDiff(img, testing::gradientFrame(kW, kH, k + 1))) << "frame " << k;
    }
  });
  EXPECT_EQ(seen, kFrames);
}

TEST(EncoderTest, VideoOnlyFileHasNoAudioStream) {
  TempDir dir;
  const std::string path = dir.file("v.mp4");
  encodeGradient(path, false);
  testing::expectWellFormedMp4(path, kW, kH, kFrames, 25, 0.0);
}

TEST(EncoderTest, OtherFrameRatesGetExactTimestamps) {
  TempDir dir;
  const std::string path = dir.file("30.mp4");
  EncodeOptions o;
  o.width = 64;
  o.height = 48;
  o.fps = 30;
  {
    Mp4Writer w(path, o, true);
    w.writeAudio(testing::tone(1.0), 16000);
    for (int k = 0; k < 30; ++k) w.writeVideoFrame(testing::gradientFrame(64, 48, k));
    w.finish();
  }
  testing::expectWellFormedMp4(path, 64, 48, 30, 30, 1.0);
}

TEST(EncoderTest, CrfAndPresetReachX264) {
  // x264 writes its settings into an SEI message of the stream.
  TempDir dir;
  EncodeOptions fine, coarse;
  fine.crf = 12;
  coarse.crf = 40;
  coarse.preset = "ultrafast";
  encodeGradient(dir.file("fine.mp4"), false, fine);
  encodeGradient(dir.file("coarse.mp4"), false, coarse);
  const std::string f = testing::fileText(dir.file("fine.mp4"));
  const std::string c = testing::fileText(dir.file("coarse.mp4"));
  EXPECT_NE(f.find("crf=12.0"), std::string::npos);
  EXPECT_NE(c.find("crf=40.0"), std::string::npos);
  EXPECT_NE(c.find("subme=0"), std::string::npos);  // ultrafast
  EXPECT_NE(f.find("subme=2"), std::string::npos);  // veryfast
  EXPECT_GT(f.size(), c.size());
}

TEST(EncoderTest, ValidateNamesTheBadField) {
  EXPECT_NO_THROW(validate(EncodeOptions{}));
  struct Case {
    EncodeOptions o;
    std::string field;
  };
  std::vector<Case> cases;
  auto with = [](auto change) {
    EncodeOptions o;
    change(o);
    return o;
  };
  cases.push_back({with([](EncodeOptions& o) { o.width = 641; }), "width"});
  cases.push_back({with([](EncodeOptions& o) { o.height = 479; }), "height"});
  cases.push_back({with([](EncodeOptions& o) { o.width = 0; }), "width"});
  cases.push_back({with([](EncodeOptions& o) { o.height = 0; }), "height"});
  cases.push_back({with([](EncodeOptions& o) { o.width = 8194; }), "width"});
  cases.push_back({with([](EncodeOptions& o) { o.width = 14; }), "width"});
  cases.push_back({with([](EncodeOptions& o) { o.fps = 0; }), "fps"});
  cases.push_back({with([](EncodeOptions& o) { o.fps = 500; }), "fps"});
  cases.push_back({with([](EncodeOptions& o) { o.crf = 60; }), "crf"});
  cases.push_back({with([](EncodeOptions& o) { o.crf = -1; }), "crf"});
  cases.push_back({with([](EncodeOptions& o) { o.preset = "nosuch"; }), "preset"});
  cases.push_back({with([](EncodeOptions& o) { o.audio_rate = 12345; }), "audio_rate"});
  for (const Case& c : cases) {
    try {
      validate(c.o);
      ADD_FAILURE() << c.field << " accepted";
    } catch (const RenderError& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
      EXPECT_EQ(e.subject(), "encode option " + c.field) << e.what();
    }
  }
  for (const std::string& p : x264Presets()) {
    EncodeOptions o;
    o.preset = p;
    EXPECT_NO_THROW(validate(o)) << p;
  }
}

TEST(EncoderTest, InvalidOptionsOpenNothing) {
  TempDir dir;
  EncodeOptions o;
  o.width = 641;
  EXPECT_THROW(Mp4Writer(dir.file("x.mp4"), o, false), RenderError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(EncoderTest, UnwritablePathThrowsAndLeavesNothing) {
  try {
    Mp4Writer w("/nonexistent/x.mp4", EncodeOptions{}, true);
    ADD_FAILURE() << "opened /nonexistent/x.mp4";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.mp4"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists("/nonexistent"));
  TempDir dir;
  EXPECT_THROW(Mp4Writer(dir.path().string(), EncodeOptions{}, false), RenderError);  // a folder
  EXPECT_THROW(Mp4Writer(dir.file("missing/x.mp4"), EncodeOptions{}, false), RenderError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(EncoderTest, AbandonedWriterLeavesNoFileNorTemporary) {
  TempDir dir;
  const std::string path = dir.file("clip.mp4");
  {
    EncodeOptions o;
    o.width = kW;
    o.height = kH;
    Mp4Writer w(path, o, true);
    w.writeAudio(testing::tone(1.0), 16000);
    for (int k = 0; k < 10; ++k) w.writeVideoFrame(testing::gradientFrame(kW, kH, k));
    EXPECT_FALSE(std::filesystem::exists(path));  // not there before finish()
  }                                               // no finish()
  EXPECT_TRUE(dir.entries().empty());
}

TEST(EncoderTest, FailedFinishLeavesTheTargetAndNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("clip.mp4");
  EncodeOptions o;
  o.width = kW;
  o.height = kH;
  Mp4Writer w(path, o, false);
  for (int k = 0; k < 3; ++k) w.writeVideoFrame(testing::gradientFrame(kW, kH, k));
  // A non-empty folder takes the target's name before finish(): putting the file in place fails.
  std::filesystem::create_directories(dir.path() / "clip.mp4" / "inside");
  try {
    w.finish();
    ADD_FAILURE() << "finish() over a folder succeeded";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.subject(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.mp4"});
  EXPECT_TRUE(std::filesystem::is_directory(dir.path() / "clip.mp4" / "inside"));
}

TEST(EncoderTest, ExistingFileIsReplacedOnlyWhenComplete) {
  TempDir dir;
  const std::string path = dir.file("clip.mp4");
  { std::ofstream(path) << "old"; }
  {
    EncodeOptions o;
    o.width = kW;
    o.height = kH;
    Mp4Writer w(path, o, false);
    w.writeVideoFrame(testing::gradientFrame(kW, kH, 0));
  }
  EXPECT_EQ(testing::fileText(path), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.mp4"});
  encodeGradient(path, false);
  EXPECT_NE(testing::fileText(path), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.mp4"});
}

TEST(EncoderTest, MisuseIsAnError) {
  TempDir dir;
  EncodeOptions o;
  o.width = kW;
  o.height = kH;
  {
    Mp4Writer w(dir.file("a.mp4"), o, true);
    // Audio must come first; a wrong-sized frame is refused; finish needs frames.
    EXPECT_THROW(w.writeVideoFrame(testing::gradientFrame(kW, kH, 0)), RenderError);
    EXPECT_THROW(w.writeAudio({}, 16000), RenderError);
    EXPECT_THROW(w.writeAudio(testing::tone(0.1), 0), RenderError);
    w.writeAudio(testing::tone(0.1), 16000);
    EXPECT_THROW(w.writeAudio(testing::tone(0.1), 16000), RenderError);
    EXPECT_THROW(w.writeVideoFrame(testing::gradientFrame(kW + 2, kH, 0)), RenderError);
    EXPECT_THROW(w.finish(), RenderError);
  }
  {
    Mp4Writer w(dir.file("b.mp4"), o, true);
    w.writeAudio(testing::tone(0.1), 16000);
    w.writeVideoFrame(testing::gradientFrame(kW, kH, 0));
  }
  {
    Mp4Writer w(dir.file("c.mp4"), o, false);
    EXPECT_THROW(w.writeAudio(testing::tone(0.1), 16000), RenderError);
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(EncoderTest, RawWriterWritesFramesBackToBack) {
  TempDir dir;
  const std::string path = dir.file("frames.rgba");
  {
    RawWriter w(path, 32, 16);
    for (int k = 0; k < 5; ++k) w.writeVideoFrame(testing::gradientFrame(32, 16, k));
    EXPECT_THROW(w.writeVideoFrame(testing::gradientFrame(16, 16, 0)), RenderError);
    w.finish();
  }
  const std::string bytes = testing::fileText(path);
  ASSERT_EQ(bytes.size(), 5u * 32 * 16 * 4);
  for (int k = 0; k < 5; ++k) {
    const Image f = testing::gradientFrame(32, 16, k);
    EXPECT_EQ(bytes.compare(static_cast<std::size_t>(k) * f.rgba.size(), f.rgba.size(),
                            reinterpret_cast<const char*>(f.rgba.data()), f.rgba.size()),
              0);
  }
  {
    RawWriter w(dir.file("abandoned.rgba"), 32, 16);
    w.writeVideoFrame(testing::gradientFrame(32, 16, 0));
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"frames.rgba"});
  try {
    RawWriter w("/nonexistent/x.rgba", 32, 16);
    ADD_FAILURE() << "opened /nonexistent/x.rgba";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.subject(), "/nonexistent/x.rgba");
  }
}

TEST(EncoderTest, RawWriterReplacesAnExistingFileOnlyOnFinish) {
  TempDir dir;
  const std::string path = dir.file("frames.rgba");
  { std::ofstream(path) << "old"; }
  {
    RawWriter w(path, 32, 16);
    w.writeVideoFrame(testing::gradientFrame(32, 16, 0));
    EXPECT_EQ(testing::fileText(path), "old");
  }  // abandoned
  EXPECT_EQ(testing::fileText(path), "old");
  {
    RawWriter w(path, 32, 16);
    w.writeVideoFrame(testing::gradientFrame(32, 16, 0));
    w.finish();
  }
  EXPECT_EQ(testing::fileText(path).size(), 32u * 16 * 4);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"frames.rgba"});
}

}  // namespace
}  // namespace gesturelab::render
