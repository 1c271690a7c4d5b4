// Clips: the render -> encode pipeline (with a synthetic renderer, then the real body renderer
// on the fig2 utterance with its speech), the still, raw output, the mouth envelope, and bad
// input leaving nothing on disk.
#include "render/clip.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <thread>

#include "base/file_io.h"
#include "synth/apml.h"
#include "tests/render/media_support.h"
#include "tests/synth/test_support.h"
#include "tests/test_data.h"

namespace gesturelab::render {
namespace {

using testing::TempDir;

constexpr int kW = 160, kH = 120;
constexpr testing::Rgb kRed = {220, 40, 0};

ClipOptions solidOptions(const synth::Animation& anim) {
  ClipOptions o;
  o.encode.width = kW;
  o.encode.height = kH;
  o.frame_renderer = testing::solidFactory({{&anim, kRed}});
  return o;
}

// --- pipeline, synthetic renderer -----------------------------------------------------------

TEST(ClipTest, SyntheticClipDecodesBackWithSpeechAndStill) {
  TempDir dir;
  synth::Animation anim = testing::syntheticAnimation(33);  // 1.32 s
  synth::AnimatedGesture g1, g2;
  g1.stroke_ends = {0.9, 1.2};
  g2.stroke_ends = {0.32};  // the first stroke end: frame round(0.32 x 25) = 8
  anim.gestures = {g1, g2};
  ClipOptions o = solidOptions(anim);
  o.still_path = dir.file("still.png");
  const std::string path = dir.file("clip.mp4");
  renderClip(anim, o, path);
  testing::expectWellFormedMp4(path, kW, kH, 33, 25, 33 / 25.0, [&](int k, const Image& f) {
    const std::uint8_t* px = testing::pixel(f, kW / 2, kH / 2);
    EXPECT_NEAR(px[0], kRed[0], 10);
    EXPECT_NEAR(px[2], k % 256, 10) << "frame " << k;
  });
  EXPECT_EQ(stillFrameIndex(anim), 8u);
  const Image still = readPng(o.still_path);
  ASSERT_EQ(still.width, kW);
  ASSERT_EQ(still.height, kH);
  EXPECT_EQ(testing::pixel(still, 3, 3)[2], 8);
  EXPECT_EQ(dir.entries().size(), 2u);  // clip.mp4, still.png: no temporaries
}

TEST(ClipTest, SilentAnimationGivesVideoOnly) {
  TempDir dir;
  const synth::Animation anim = testing::syntheticAnimation(12, 25, false);
  const std::string path = dir.file("clip.mp4");
  renderClip(anim, solidOptions(anim), path);
  testing::expectWellFormedMp4(path, kW, kH, 12, 25, 0.0);
}

TEST(ClipTest, RawOutputHasEveryFrameAndNoMp4) {
  TempDir dir;
  const synth::Animation anim = testing::syntheticAnimation(21);
  ClipOptions o = solidOptions(anim);
  o.raw_path = dir.file("frames.rgba");
  renderClip(anim, o, dir.file("clip.mp4"));
  const std::string bytes = testing::fileText(o.raw_path);
  const std::size_t frame = static_cast<std::size_t>(kW) * kH * 4;
  ASSERT_EQ(bytes.size(), 21 * frame);
  for (std::size_t k = 0; k < 21; ++k) {
    EXPECT_EQ(static_cast<std::uint8_t>(bytes[k * frame + 2]), k) << k;  // B of the first pixel
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"frames.rgba"});
}

// The producer never sees more than frameQueueCapacity() distinct frame buffers: memory is
// bounded however long the clip.
class BufferCountingRenderer : public FrameRenderer {
 public:
  explicit BufferCountingRenderer(std::set<const void*>& seen) : seen_(seen) {}
  void render(std::size_t k, Image& out) override {
    testing::SolidRenderer(kRed, kW, kH).render(k, out);
    seen_.insert(out.rgba.data());
  }

 private:
  std::set<const void*>& seen_;
};

TEST(ClipTest, FramesInFlightAreBounded) {
  TempDir dir;
  const synth::Animation anim = testing::syntheticAnimation(120, 25, false);
  std::set<const void*> seen;
  ClipOptions o = solidOptions(anim);
  o.frame_renderer = [&](const synth::Animation&, const RenderOptions&) {
    return std::make_unique<BufferCountingRenderer>(seen);
  };
  o.raw_path = dir.file("frames.rgba");
  renderClip(anim, o, "");
  EXPECT_LE(seen.size(), frameQueueCapacity(kW, kH));
  EXPECT_GE(seen.size(), 1u);
}

TEST(ClipTest, QueueHoldsAboutThirtyTwoMegabytesOfFrames) {
  EXPECT_EQ(frameQueueCapacity(640, 480), 24u);
  EXPECT_EQ(frameQueueCapacity(1280, 960), 8u);  // a ranked grid of 640x480 cells
  EXPECT_EQ(frameQueueCapacity(1280, 720), 9u);
  EXPECT_EQ(frameQueueCapacity(16, 16), 24u);
}

TEST(ClipTest, TheRendererRunsOnItsOwnThread) {
  TempDir dir;
  const synth::Animation anim = testing::syntheticAnimation(5, 25, false);
  std::thread::id made, used;
  ClipOptions o = solidOptions(anim);
  struct R : FrameRenderer {
    std::thread::id* used;
    void render(std::size_t k, Image& out) override {
      *used = std::this_thread::get_id();
      testing::SolidRenderer(kRed, kW, kH).render(k, out);
    }
  };
  o.frame_renderer = [&](const synth::Animation&, const RenderOptions&) {
    made = std::this_thread::get_id();
    auto r = std::make_unique<R>();
    r->used = &used;
    return r;
  };
  renderClip(anim, o, dir.file("c.mp4"));
  EXPECT_TRUE(made != std::this_thread::get_id());
  EXPECT_TRUE(made == used);
}

TEST(ClipTest, ARendererErrorStopsBothThreadsAndLeavesNothing) {
  TempDir dir;
  const synth::Animation anim = testing::syntheticAnimation(60);
  struct Failing : FrameRenderer {
    void render(std::size_t k, Image& out) override {
      if (k == 20) throw RenderError("GL exploded at frame 20");
      testing::SolidRenderer(kRed, kW, kH).render(k, out);
    }
  };
  ClipOptions o = solidOptions(anim);
  o.frame_renderer = [](const synth::Animation&, const RenderOptions&) {
    return std::make_unique<Failing>();
  };
  o.still_path = dir.file("still.png");
  try {
    renderClip(anim, o, dir.file("clip.mp4"));
    ADD_FAILURE() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 20"), std::string::npos) << e.what();
  }
  // A renderer that returns the wrong size is caught too.
  o.frame_renderer = [](const synth::Animation&, const RenderOptions&) {
    return std::make_unique<testing::SolidRenderer>(kRed, kW + 2, kH);
  };
  EXPECT_THROW(renderClip(anim, o, dir.file("clip.mp4")), RenderError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ClipTest, BadInputFailsWithAClearMessageAndLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("clip.mp4");
  // `subject`, when given: what RenderError::subject() must name.
  auto expectFailure = [&](const synth::Animation& anim, const ClipOptions& o,
                           const std::string& out, const std::string& words,
                           const std::string& subject = "") {
    try {
      renderClip(anim, o, out);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const RenderError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      if (!subject.empty()) {
        EXPECT_EQ(e.subject(), subject) << e.what();
      }
    }
    EXPECT_TRUE(dir.entries().empty()) << words;
  };
  const synth::Animation good = testing::syntheticAnimation(10);
  synth::Animation no_words = good;
  no_words.speech.words.clear();
  expectFailure(no_words, solidOptions(no_words), path, "no words");
  synth::Animation no_frames = good;
  no_frames.frames.clear();
  expectFailure(no_frames, solidOptions(no_frames), path, "no frames");
  synth::Animation short_frames = good;
  short_frames.frames.pop_back();
  expectFailure(short_frames, solidOptions(short_frames), path, "ceil(duration x fps)");
  ClipOptions o = solidOptions(good);
  o.encode.fps = 30;
  expectFailure(good, o, path, "fps");
  o = solidOptions(good);
  o.encode.width = 161;
  expectFailure(good, o, path, "width", "encode option width");
  o = solidOptions(good);
  o.encode.crf = 60;
  expectFailure(good, o, path, "crf", "encode option crf");
  expectFailure(good, solidOptions(good), "/nonexistent/x.mp4", "/nonexistent/x.mp4");
  o = solidOptions(good);
  o.raw_path = "/nonexistent/x.rgba";
  expectFailure(good, o, path, "/nonexistent/x.rgba");
  o = solidOptions(good);
  o.still_path = dir.file("missing/still.png");
  expectFailure(good, o, path, "missing", o.still_path);
}

// A still that cannot be written fails the clip before the clip replaces anything: an existing
// clip keeps its bytes and no temporary is left.
TEST(ClipTest, AStillThatCannotBeWrittenLeavesTheOldClip) {
  TempDir dir;
  const std::string path = dir.file("clip.mp4");
  const std::string old_bytes = "an earlier clip";
  base::writeFileAtomic(path, old_bytes);
  const synth::Animation anim = testing::syntheticAnimation(10);
  ClipOptions o = solidOptions(anim);
  o.still_path = dir.file("still.png");
  std::filesystem::create_directory(
      o.still_path);  // its folder exists, but the name is taken by a folder
  try {
    renderClip(anim, o, path);
    ADD_FAILURE() << "a still over a folder was accepted";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.subject(), o.still_path) << e.what();
  }
  EXPECT_EQ(base::readFile(path), old_bytes);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"clip.mp4", "still.png"}));
}

// --- mouth ----------------------------------------------------------------------------------

TEST(MouthTest, EnvelopeFollowsTheWaveformWithinZeroToOne) {
  synth::SpeechTiming s;
  s.sample_rate = 16000;
  s.samples.assign(48000, 0);  // 3 s: silence, tone 1..2 s, silence
  const std::vector<std::int16_t> t = testing::tone(1.0, 16000, 200, 0.6);
  std::copy(t.begin(), t.end(), s.samples.begin() + 16000);
  const MouthEnvelope env(s);
  for (double x = -0.5; x < 3.5; x += 0.005) {
    const double v = env.at(x);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_NEAR(env.at(0.5), 0.0, 1e-9);
  EXPECT_NEAR(env.at(1.5), 1.0, 0.05);
  EXPECT_NEAR(env.at(2.5), 0.0, 1e-9);
  EXPECT_NEAR(mouthOpenAt(s, 1.5), env.at(1.5), 1e-12);
  // Louder speech is not "more open" than the utterance's own 95th percentile allows: scaling
  // the waveform leaves the envelope unchanged.
  synth::SpeechTiming quiet = s;
  for (auto& v : quiet.samples) v = static_cast<std::int16_t>(v / 4);
  EXPECT_NEAR(MouthEnvelope(quiet).at(1.5), env.at(1.5), 0.02);
  // All silence: closed.
  synth::SpeechTiming silent;
  silent.samples.assign(16000, 0);
  EXPECT_EQ(MouthEnvelope(silent).at(0.5), 0.0);
}

TEST(MouthTest, WithoutSamplesVowelsOpenAndPausesClose) {
  synth::SpeechTiming s;
  s.phones = {
      {"pau", 0.0, 0.2, -1}, {"h", 0.2, 0.3, 0}, {"ay", 0.3, 0.5, 0}, {"pau", 0.5, 0.8, -1}};
  EXPECT_EQ(mouthOpenAt(s, 0.1), 0.0);
  EXPECT_NEAR(mouthOpenAt(s, 0.25), 0.3, 1e-9);
  EXPECT_NEAR(mouthOpenAt(s, 0.4), 1.0, 1e-9);  // the vowel's middle
  EXPECT_EQ(mouthOpenAt(s, 0.6), 0.0);
  EXPECT_EQ(mouthOpenAt(s, 5.0), 0.0);
}

// --- the real body renderer on fig2 with speech ---------------------------------------------

const synth::Animation& fig2WithSpeech() {
  static const synth::Animation anim = [] {
    const synth::Apml apml = synth::loadApml(test_data::dataDir().utterance("fig2"));
    const synth::SpeechTiming speech = synth::synthesizeSpeech(apml.words);  // audio kept
    return synth::synthesize(apml, speech, synth::testing::builtinLexicon(),
                             synth::testing::defaultAgent(), synth::Expressivity{});
  }();
  return anim;
}

TEST(ClipTest, Fig2RendersToAWellFormedMp4WithItsSpeech) {
  TempDir dir;
  const synth::Animation& anim = fig2WithSpeech();
  ASSERT_FALSE(anim.speech.samples.empty());
  ClipOptions o;
  o.encode.width = 320;
  o.encode.height = 240;
  o.still_path = dir.file("still.png");
  const std::string path = dir.file("fig2.mp4");
  renderClip(anim, o, path);
  const auto frames = static_cast<std::int64_t>(std::ceil(anim.duration * 25 - 1e-9));
  ASSERT_EQ(static_cast<std::int64_t>(anim.frames.size()), frames);
  const double speech_seconds =
      std::min(static_cast<double>(anim.speech.samples.size()) / anim.speech.sample_rate,
               static_cast<double>(frames) / 25);
  const testing::MediaInfo m =
      testing::expectWellFormedMp4(path, 320, 240, frames, 25, speech_seconds);
  EXPECT_NEAR(m.duration, anim.duration, 1.0 / 25);  // the speech's duration, within a frame
  const Image still = readPng(o.still_path);
  EXPECT_EQ(still.width, 320);
  EXPECT_EQ(still.height, 240);
  // The still is a rendered body, not an empty frame: not all pixels are background.
  std::size_t differing = 0;
  for (std::size_t i = 0; i < still.rgba.size(); i += 4) {
    differing += still.rgba[i] != kLitBackground[0] || still.rgba[i + 1] != kLitBackground[1];
  }
  EXPECT_GT(differing, still.rgba.size() / 4 / 50);
}

TEST(ClipTest, Fig2RawFramesHaveTheExactSize) {
  TempDir dir;
  const synth::Animation& anim = fig2WithSpeech();
  ClipOptions o;
  o.encode.width = 160;
  o.encode.height = 120;
  o.raw_path = dir.file("fig2.rgba");
  renderClip(anim, o, "");
  EXPECT_EQ(std::filesystem::file_size(o.raw_path), anim.frames.size() * 160 * 120 * 4);
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A renderer prepared on another thread while the animation is made gives the same frames as
// one made on the render thread, on the skeleton it was prepared for and on another one.
TEST(ClipTest, RendererPreparedDuringSynthesisGivesTheSameFrames) {
  TempDir dir;
  synth::Animation tall = fig2WithSpeech();
  synth::BodyDimensions body;
  body.upper_arm = 0.33;
  body.forearm = 0.29;
  tall.skeleton = synth::Skeleton::build(body);
  for (const synth::Animation* anim :
       {&fig2WithSpeech(), static_cast<const synth::Animation*>(&tall)}) {
    ClipOptions o;
    o.encode.width = 320;
    o.encode.height = 240;
    o.raw_path = dir.file("plain.rgba");
    renderClip(*anim, o, "");
    o.raw_path = dir.file("prepared.rgba");
    bool made_on_this_thread = false;
    const std::thread::id caller = std::this_thread::get_id();
    const synth::Animation got = renderClip(
        fig2WithSpeech().skeleton,
        [&] {
          made_on_this_thread = std::this_thread::get_id() == caller;
          return *anim;
        },
        o, "");
    EXPECT_TRUE(made_on_this_thread);
    EXPECT_EQ(got.frames.size(), anim->frames.size());
    const std::vector<std::uint8_t> plain = readBytes(dir.file("plain.rgba"));
    ASSERT_EQ(plain.size(), anim->frames.size() * 320 * 240 * 4);
    EXPECT_TRUE(plain == readBytes(dir.file("prepared.rgba")))
        << (anim == &tall ? "other skeleton" : "same skeleton");
  }
}

TEST(ClipTest, AFailingSynthesisComesOutAsItIsAndLeavesNothing) {
  TempDir dir;
  ClipOptions o;
  o.encode.width = 160;
  o.encode.height = 120;
  try {
    renderClip(
        fig2WithSpeech().skeleton,
        []() -> synth::Animation { throw synth::SynthError("no such utterance"); }, o,
        dir.file("x.mp4"));
    ADD_FAILURE() << "no exception";
  } catch (const synth::SynthError& e) {
    EXPECT_NE(std::string(e.what()).find("no such utterance"), std::string::npos);
  }
  EXPECT_TRUE(dir.entries().empty());
  // An animation that cannot be rendered: the clip's own error, nothing written.
  EXPECT_THROW(renderClip(
                   fig2WithSpeech().skeleton,
                   [] {
                     synth::Animation a = fig2WithSpeech();
                     a.speech.words.clear();
                     return a;
                   },
                   o, dir.file("x.mp4")),
               RenderError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ClipTest, Fig2WithoutWordsIsRefused) {
  TempDir dir;
  synth::Animation anim = fig2WithSpeech();
  anim.speech.words.clear();
  EXPECT_THROW(renderClip(anim, ClipOptions{}, dir.file("x.mp4")), RenderError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MouthTest, RealSpeechOpensTheMouthDuringWords) {
  const synth::Animation& anim = fig2WithSpeech();
  const MouthEnvelope env(anim.speech);
  double inside = 0;
  int n = 0;
  for (const synth::SpokenWord& w : anim.speech.words) {
    if (w.end <= w.start) continue;
    inside += env.at(0.5 * (w.start + w.end));
    ++n;
  }
  ASSERT_GT(n, 0);
  EXPECT_GT(inside / n, 0.2);
  EXPECT_LT(env.at(anim.duration + 1), 1e-9);
}

}  // namespace
}  // namespace gesturelab::render
