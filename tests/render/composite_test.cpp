// Paired and ranked composites. Members are drawn by a synthetic renderer (a solid colour per
// member, the frame index in blue) so that the real layout code can be checked exactly on the
// raw frames (size, cell order, which member frame each cell shows, gaps, labels) and then
// approximately on the decoded MP4.
#include "render/composite.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "synth/apml.h"
#include "tests/render/media_support.h"
#include "tests/synth/test_support.h"
#include "tests/test_data.h"

namespace gesturelab::render {
namespace {

using testing::Rgb;
using testing::TempDir;

constexpr int kW = 192, kH = 144;  // cell size
constexpr Rgb kColours[4] = {{200, 60, 0}, {60, 200, 0}, {200, 200, 0}, {60, 60, 0}};

ClipOptions options(const std::map<const synth::Animation*, Rgb>& colours, int fps = 25) {
  ClipOptions o;
  o.encode.width = kW;
  o.encode.height = kH;
  o.encode.fps = fps;
  o.frame_renderer = testing::solidFactory(colours);
  return o;
}

// Frame-by-frame view of a raw RGBA file.
std::vector<Image> readRaw(const std::string& path, int w, int h) {
  const std::string bytes = testing::fileText(path);
  const std::size_t size = static_cast<std::size_t>(w) * h * 4;
  EXPECT_EQ(bytes.size() % size, 0u);
  std::vector<Image> frames;
  for (std::size_t off = 0; off + size <= bytes.size(); off += size) {
    Image f{w, h,
            std::vector<std::uint8_t>(bytes.begin() + static_cast<std::ptrdiff_t>(off),
                                      bytes.begin() + static_cast<std::ptrdiff_t>(off + size))};
    frames.push_back(std::move(f));
  }
  return frames;
}

Image crop(const Image& img, int x0, int y0, int w, int h) {
  Image c{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y) {
    std::copy_n(testing::pixel(img, x0, y0 + y), static_cast<std::size_t>(w) * 4,
                c.rgba.data() + static_cast<std::size_t>(y) * w * 4);
  }
  return c;
}

// What a cell must show: the member's frame k with its label at the documented place.
Image expectedCell(Rgb colour, std::size_t k, const std::string& label) {
  Image img;
  testing::SolidRenderer(colour, kW, kH).render(k, img);
  const LabelPlacement p = labelPlacement(kW, kH);
  LabelPainter(p.pixel_height).draw(img, label, p.x, p.y);
  return img;
}

// Pixels of exactly the label text colour inside / outside the label box of a cell.
std::pair<int, int> labelInk(const Image& cell, const std::string& label) {
  const LabelPlacement p = labelPlacement(kW, kH);
  const LabelBox box = LabelPainter(p.pixel_height).measure(label, p.x, p.y);
  int inside = 0, outside = 0;
  for (int y = 0; y < cell.height; ++y) {
    for (int x = 0; x < cell.width; ++x) {
      const std::uint8_t* px = testing::pixel(cell, x, y);
      if (px[0] != kLabelTextColour[0] || px[1] != kLabelTextColour[1] ||
          px[2] != kLabelTextColour[2]) {
        continue;
      }
      const bool in = x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
      (in ? inside : outside)++;
    }
  }
  return {inside, outside};
}

// Approximate checks on a decoded cell: member colour in the middle, a light-on-dark label in
// the label box.
void expectDecodedCell(const Image& frame, int x0, int y0, Rgb colour, const std::string& label,
                       const std::string& what) {
  const std::uint8_t* mid = testing::pixel(frame, x0 + kW / 2, y0 + kH / 2);
  EXPECT_NEAR(mid[0], colour[0], 12) << what;
  EXPECT_NEAR(mid[1], colour[1], 12) << what;
  const LabelPlacement p = labelPlacement(kW, kH);
  const LabelBox box = LabelPainter(p.pixel_height).measure(label, p.x, p.y);
  int light = 0, dark = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x) {
      const std::uint8_t* px = testing::pixel(frame, x0 + x, y0 + y);
      const int lum = (px[0] + px[1] + px[2]) / 3;
      light += lum > 200;
      dark += lum < 50;
    }
  }
  EXPECT_GT(light, 10) << what << ": no label text";
  EXPECT_GT(dark, 10) << what << ": no label box";
}

// --- labels ---------------------------------------------------------------------------------

TEST(LabelPainterTest, DrawsTextInsideItsBoxOnly) {
  LabelPainter painter(32);
  Image img;
  testing::SolidRenderer({90, 90, 0}, 200, 100).render(90, img);
  const LabelBox box = painter.draw(img, "A", 20, 10);
  EXPECT_EQ(box.x, 20);
  EXPECT_EQ(box.y, 10);
  EXPECT_GT(box.width, 16);
  EXPECT_GT(box.height, 20);
  int ink = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* px = testing::pixel(img, x, y);
      const bool in = x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
      if (!in) {
        ASSERT_EQ(px[0], 90);  // untouched outside the box
        continue;
      }
      ink += px[0] == 255 && px[1] == 255 && px[2] == 255;
      EXPECT_EQ(px[0], px[2]);  // grey levels between box and text colour
    }
  }
  EXPECT_GT(ink, 30);
  // Corners of the box are box colour (padding).
  EXPECT_EQ(testing::pixel(img, box.x, box.y)[0], kLabelBoxColour[0]);
  EXPECT_EQ(testing::pixel(img, box.x + box.width - 1, box.y + box.height - 1)[0],
            kLabelBoxColour[0]);
}

TEST(LabelPainterTest, DifferentTextsAndSizesDiffer) {
  LabelPainter small(16), large(48);
  EXPECT_GT(large.measure("1").height, small.measure("1").height);
  EXPECT_GT(small.measure("AB").width, small.measure("A").width);
  Image one, four;
  testing::SolidRenderer({0, 0, 0}, 64, 64).render(0, one);
  four = one;
  small.draw(one, "1", 0, 0);
  small.draw(four, "4", 0, 0);
  EXPECT_NE(one.rgba, four.rgba);
  Image edge = four;
  EXPECT_NO_THROW(small.draw(edge, "4", 60, -5));  // clipped, not an error
  EXPECT_THROW(small.draw(edge, "", 0, 0), RenderError);
  EXPECT_THROW(small.draw(edge, "   ", 0, 0), RenderError);
  EXPECT_THROW(LabelPainter(0), RenderError);
}

// --- layout, exact (raw frames) -------------------------------------------------------------

TEST(CompositeTest, SideBySidePutsALeftAndBRightWithLabels) {
  TempDir dir;
  const synth::Animation a = testing::syntheticAnimation(10), b = testing::syntheticAnimation(14);
  ClipOptions o = options({{&a, kColours[0]}, {&b, kColours[1]}});
  o.raw_path = dir.file("pair.rgba");
  renderPaired(a, b, PairLayout::SideBySide, o, "");
  const std::vector<Image> frames = readRaw(o.raw_path, 2 * kW, kH);
  ASSERT_EQ(frames.size(), 14u);  // the longer member
  for (std::size_t k = 0; k < frames.size(); ++k) {
    // A holds its last frame (9) once it is over.
    EXPECT_EQ(crop(frames[k], 0, 0, kW, kH).rgba,
              expectedCell(kColours[0], std::min<std::size_t>(k, 9), "A").rgba)
        << k;
    EXPECT_EQ(crop(frames[k], kW, 0, kW, kH).rgba, expectedCell(kColours[1], k, "B").rgba) << k;
  }
  const auto [in_a, out_a] = labelInk(crop(frames[0], 0, 0, kW, kH), "A");
  const auto [in_b, out_b] = labelInk(crop(frames[0], kW, 0, kW, kH), "B");
  EXPECT_GT(in_a, 5);
  EXPECT_GT(in_b, 5);
  EXPECT_EQ(out_a + out_b, 0);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"pair.rgba"});
}

TEST(CompositeTest, GridPutsOneToFourInReadingOrder) {
  TempDir dir;
  const synth::Animation m1 = testing::syntheticAnimation(8), m2 = testing::syntheticAnimation(9),
                         m3 = testing::syntheticAnimation(10), m4 = testing::syntheticAnimation(11);
  ClipOptions o =
      options({{&m1, kColours[0]}, {&m2, kColours[1]}, {&m3, kColours[2]}, {&m4, kColours[3]}});
  o.raw_path = dir.file("grid.rgba");
  renderRanked({&m1, &m2, &m3, &m4}, RankLayout::Grid, o, "");
  const std::vector<Image> frames = readRaw(o.raw_path, 2 * kW, 2 * kH);
  ASSERT_EQ(frames.size(), 11u);
  const std::size_t last[4] = {7, 8, 9, 10};
  for (std::size_t k = 0; k < frames.size(); ++k) {
    for (int i = 0; i < 4; ++i) {
      const Image cell = crop(frames[k], (i % 2) * kW, (i / 2) * kH, kW, kH);
      EXPECT_EQ(cell.rgba,
                expectedCell(kColours[i], std::min(k, last[i]), std::to_string(i + 1)).rgba)
          << "frame " << k << " cell " << i + 1;
    }
  }
}

TEST(CompositeTest, SequentialPairIsAThenGreyGapThenB) {
  TempDir dir;
  const synth::Animation a = testing::syntheticAnimation(10), b = testing::syntheticAnimation(12);
  ClipOptions o = options({{&a, kColours[0]}, {&b, kColours[1]}});
  o.raw_path = dir.file("seq.rgba");
  renderPaired(a, b, PairLayout::Sequential, o, "");
  const std::vector<Image> frames = readRaw(o.raw_path, kW, kH);
  const std::size_t gap = 25;  // kGapSeconds at 25 fps
  ASSERT_EQ(frames.size(), 10 + gap + 12);
  Image grey;
  testing::SolidRenderer({kGapGrey[0], kGapGrey[1]}, kW, kH).render(kGapGrey[2], grey);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (k < 10) {
      EXPECT_EQ(frames[k].rgba, expectedCell(kColours[0], k, "A").rgba) << k;
    } else if (k < 10 + gap) {
      EXPECT_EQ(frames[k].rgba, grey.rgba) << k;
    } else {
      EXPECT_EQ(frames[k].rgba, expectedCell(kColours[1], k - 10 - gap, "B").rgba) << k;
    }
  }
}

TEST(CompositeTest, SequentialRankingHasFourLabelledMembersAndGapsAtTheFrameRate) {
  TempDir dir;
  const int fps = 10;
  const synth::Animation m1 = testing::syntheticAnimation(5, fps),
                         m2 = testing::syntheticAnimation(6, fps),
                         m3 = testing::syntheticAnimation(7, fps),
                         m4 = testing::syntheticAnimation(8, fps);
  ClipOptions o = options(
      {{&m1, kColours[0]}, {&m2, kColours[1]}, {&m3, kColours[2]}, {&m4, kColours[3]}}, fps);
  o.raw_path = dir.file("rank.rgba");
  renderRanked({&m1, &m2, &m3, &m4}, RankLayout::Sequential, o, "");
  const std::vector<Image> frames = readRaw(o.raw_path, kW, kH);
  const std::size_t gap = 10, n[4] = {5, 6, 7, 8};
  ASSERT_EQ(frames.size(), 5 + 6 + 7 + 8 + 3 * gap);
  std::size_t start = 0;
  for (int i = 0; i < 4; ++i) {
    for (std::size_t k = 0; k < n[i]; ++k) {
      EXPECT_EQ(frames[start + k].rgba, expectedCell(kColours[i], k, std::to_string(i + 1)).rgba)
          << "member " << i + 1 << " frame " << k;
    }
    start += n[i];
    if (i < 3) {
      for (std::size_t g = 0; g < gap; ++g) {
        EXPECT_EQ(testing::pixel(frames[start + g], kW / 2, kH / 2)[0], kGapGrey[0]);
        EXPECT_EQ(labelInk(frames[start + g], "1").first, 0);  // no label in the gap
      }
      start += gap;
    }
  }
}

// --- the MP4 files --------------------------------------------------------------------------

TEST(CompositeTest, SideBySideMp4DecodesWithMembersInOrderAndFirstMembersSpeech) {
  TempDir dir;
  const synth::Animation a = testing::syntheticAnimation(20);
  synth::Animation b = testing::syntheticAnimation(20);
  std::fill(b.speech.samples.begin(), b.speech.samples.end(), 0);  // B silent: the audio is A's
  const ClipOptions o = options({{&a, kColours[0]}, {&b, kColours[1]}});
  const std::string path = dir.file("pair.mp4");
  renderPaired(a, b, PairLayout::SideBySide, o, path);
  int checked = 0;
  const testing::MediaInfo m =
      testing::expectWellFormedMp4(path, 2 * kW, kH, 20, 25, 20 / 25.0, [&](int k, const Image& f) {
        if (k % 7 != 0) return;
        ++checked;
        expectDecodedCell(f, 0, 0, kColours[0], "A", "A, frame " + std::to_string(k));
        expectDecodedCell(f, kW, 0, kColours[1], "B", "B, frame " + std::to_string(k));
      });
  EXPECT_EQ(checked, 3);
  ASSERT_GT(m.audio_rms_per_10ms.size(), 70u);
  EXPECT_GT(m.audio_rms_per_10ms[40], 0.2);  // A's tone (amplitude 0.5: RMS 0.35)
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"pair.mp4"});
}

TEST(CompositeTest, GridMp4DecodesAt2Wx2H) {
  TempDir dir;
  const synth::Animation m1 = testing::syntheticAnimation(15), m2 = testing::syntheticAnimation(15),
                         m3 = testing::syntheticAnimation(15), m4 = testing::syntheticAnimation(15);
  const ClipOptions o =
      options({{&m1, kColours[0]}, {&m2, kColours[1]}, {&m3, kColours[2]}, {&m4, kColours[3]}});
  ClipOptions with_still = o;
  with_still.still_path = dir.file("grid.png");
  const std::string path = dir.file("grid.mp4");
  renderRanked({&m1, &m2, &m3, &m4}, RankLayout::Grid, with_still, path);
  // The still: the composite frame at member 1's still frame (no gestures: the middle, 7).
  const Image still = readPng(with_still.still_path);
  ASSERT_EQ(still.width, 2 * kW);
  ASSERT_EQ(still.height, 2 * kH);
  EXPECT_EQ(crop(still, kW, kH, kW, kH).rgba, expectedCell(kColours[3], 7, "4").rgba);
  testing::expectWellFormedMp4(path, 2 * kW, 2 * kH, 15, 25, 15 / 25.0, [&](int k, const Image& f) {
    if (k != 7) return;
    for (int i = 0; i < 4; ++i) {
      expectDecodedCell(f, (i % 2) * kW, (i / 2) * kH, kColours[i], std::to_string(i + 1),
                        "cell " + std::to_string(i + 1));
    }
  });
}

TEST(CompositeTest, SequentialMp4HasEachMembersSpeechAndSilenceInTheGap) {
  TempDir dir;
  const synth::Animation a = testing::syntheticAnimation(20), b = testing::syntheticAnimation(30);
  const ClipOptions o = options({{&a, kColours[0]}, {&b, kColours[1]}});
  const std::string path = dir.file("seq.mp4");
  renderPaired(a, b, PairLayout::Sequential, o, path);
  const int total = 20 + 25 + 30;
  const testing::MediaInfo m = testing::expectWellFormedMp4(
      path, kW, kH, total, 25, total / 25.0, [&](int k, const Image& f) {
        if (k == 10) expectDecodedCell(f, 0, 0, kColours[0], "A", "A");
        if (k == 60) expectDecodedCell(f, 0, 0, kColours[1], "B", "B");
        if (k == 30) {
          EXPECT_NEAR(testing::pixel(f, kW / 2, kH / 2)[0], kGapGrey[0], 4);
        }
      });
  // Audio per 10 ms: A's tone over 0..0.8 s, silence over the gap 0.8..1.8 s, B's tone from 1.8 s.
  auto rms = [&](double from, double to) {
    double sum = 0;
    int n = 0;
    for (auto i = static_cast<std::size_t>(from * 100); i < static_cast<std::size_t>(to * 100);
         ++i) {
      if (i >= m.audio_rms_per_10ms.size()) break;
      sum += m.audio_rms_per_10ms[i];
      ++n;
    }
    return n ? sum / n : 0.0;
  };
  EXPECT_GT(rms(0.05, 0.75), 0.2);
  EXPECT_LT(rms(0.9, 1.7), 0.01);
  EXPECT_GT(rms(1.85, 2.95), 0.2);
}

// --- bad input ------------------------------------------------------------------------------

TEST(CompositeTest, BadMembersFailBeforeWritingAnything) {
  TempDir dir;
  const synth::Animation good = testing::syntheticAnimation(10);
  synth::Animation no_words = testing::syntheticAnimation(10);
  no_words.speech.words.clear();
  synth::Animation other_fps = testing::syntheticAnimation(12, 30);
  const ClipOptions o =
      options({{&good, kColours[0]}, {&no_words, kColours[1]}, {&other_fps, kColours[2]}});
  const std::string path = dir.file("x.mp4");
  try {
    renderPaired(good, no_words, PairLayout::SideBySide, o, path);
    ADD_FAILURE() << "accepted a member without words";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("member B"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no words"), std::string::npos) << e.what();
  }
  EXPECT_THROW(renderPaired(other_fps, good, PairLayout::Sequential, o, path), RenderError);
  EXPECT_THROW(renderRanked({&good, &good, nullptr, &good}, RankLayout::Grid, o, path),
               RenderError);
  EXPECT_THROW(renderRanked({&good, &good, &no_words, &good}, RankLayout::Sequential, o, path),
               RenderError);
  ClipOptions huge = o;
  huge.encode.width = 4200;  // 2 x 4200 > 8192
  EXPECT_THROW(renderPaired(good, good, PairLayout::SideBySide, huge, path), RenderError);
  EXPECT_THROW(renderPaired(good, good, PairLayout::SideBySide, o, "/nonexistent/x.mp4"),
               RenderError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CompositeTest, AFailingMemberRendererLeavesNothing) {
  TempDir dir;
  const synth::Animation a = testing::syntheticAnimation(10), b = testing::syntheticAnimation(10);
  ClipOptions o = options({{&a, kColours[0]}});
  o.frame_renderer = [&](const synth::Animation& anim,
                         const RenderOptions& r) -> std::unique_ptr<FrameRenderer> {
    if (&anim == &b) throw RenderError("no GL for B");
    return std::make_unique<testing::SolidRenderer>(kColours[0], r.width, r.height);
  };
  EXPECT_THROW(renderPaired(a, b, PairLayout::Sequential, o, dir.file("x.mp4")), RenderError);
  EXPECT_THROW(renderPaired(a, b, PairLayout::SideBySide, o, dir.file("x.mp4")), RenderError);
  EXPECT_TRUE(dir.entries().empty());
}

// --- the body renderer, from concurrent workers ---------------------------------------------

// Without options.frame_renderer each member gets a body renderer (a GL context of its own) on
// the calling worker's render thread: two workers rendering ranked composites at once (as the
// stimulus builder's -j 2 would) each get the frames a lone render gets, byte for byte. Run under
// ASan (./lab test) and TSan (the tsan preset) too.
TEST(CompositeTest, RankedWithoutAFrameRendererRunsOnTwoConcurrentWorkers) {
  const synth::Apml apml = synth::loadApml(test_data::dataDir().utterance("fig2"));
  const synth::SpeechTiming speech = synth::synthesizeSpeech(apml.words);
  const synth::Expressivity generic = synth::testing::defaultAgent().defaults;
  synth::Expressivity wide = generic;
  wide.spc = 1.0;
  const synth::Animation neutral = synth::synthesize(apml, speech, synth::testing::builtinLexicon(),
                                                     synth::testing::defaultAgent(), generic);
  const synth::Animation expanded = synth::synthesize(
      apml, speech, synth::testing::builtinLexicon(), synth::testing::defaultAgent(), wide);
  const std::array<const synth::Animation*, 4> members = {&neutral, &expanded, &expanded, &neutral};
  ClipOptions o;  // no frame_renderer: the body renderer
  o.encode.width = 96;
  o.encode.height = 72;
  o.render.flat_colour = false;
  const auto render = [&](RankLayout layout, const std::string& raw) {
    ClipOptions with_raw = o;
    with_raw.raw_path = raw;
    renderRanked(members, layout, with_raw, "");
  };
  TempDir dir;
  for (const RankLayout layout : {RankLayout::Grid, RankLayout::Sequential}) {
    const std::string name = layout == RankLayout::Grid ? "grid" : "sequential";
    render(layout, dir.file(name + "-alone.rgba"));  // the reference, one worker
    std::array<std::string, 2> errors;
    std::vector<std::thread> workers;
    for (std::size_t w = 0; w < errors.size(); ++w) {
      workers.emplace_back([&, w] {
        try {
          render(layout, dir.file(name + "-" + std::to_string(w) + ".rgba"));
        } catch (const std::exception& e) {
          errors[w] = e.what();
        }
      });
    }
    for (std::thread& t : workers) t.join();
    const std::string alone = testing::fileText(dir.file(name + "-alone.rgba"));
    const std::size_t cells = layout == RankLayout::Grid ? 4 : 1;
    EXPECT_GE(alone.size(), neutral.frames.size() * cells * 96 * 72 * 4) << name;
    std::size_t body = 0;  // pixels that are not the background: the mannequin was drawn
    for (std::size_t i = 0; i < alone.size(); i += 4)
      body += static_cast<std::uint8_t>(alone[i]) != kLitBackground[0] ||
              static_cast<std::uint8_t>(alone[i + 1]) != kLitBackground[1];
    EXPECT_GT(body, alone.size() / 4 / 50) << name;
    for (std::size_t w = 0; w < errors.size(); ++w) {
      EXPECT_EQ(errors[w], "") << name << " worker " << w;
      EXPECT_TRUE(testing::fileText(dir.file(name + "-" + std::to_string(w) + ".rgba")) == alone)
          << name << " worker " << w << ": not the frames of a lone render";
    }
  }
}

}  // namespace
}  // namespace gesturelab::render
