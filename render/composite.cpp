// Paired and ranked composites, and FreeType labels.
#include "render/composite.h"

#include <ft2build.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>
#include <vector>
#include FT_FREETYPE_H

#include "render/limits.h"

#ifndef GESTURELAB_FONT_FILE
#define GESTURELAB_FONT_FILE "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf"
#endif

namespace gesturelab::render {
namespace {

// --- FreeType handles -----------------------------------------------------------------------

struct FtLibraryDeleter {
  void operator()(FT_Library lib) const { FT_Done_FreeType(lib); }
};
struct FtFaceDeleter {
  void operator()(FT_Face face) const { FT_Done_Face(face); }
};
using FtLibraryPtr = std::unique_ptr<FT_LibraryRec_, FtLibraryDeleter>;
using FtFacePtr = std::unique_ptr<FT_FaceRec_, FtFaceDeleter>;

// UTF-8 -> code points; a malformed sequence becomes U+FFFD.
std::vector<char32_t> decodeUtf8(const std::string& s) {
  std::vector<char32_t> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t extra = 0;
    char32_t cp = c;
    if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07;
    } else if (c >= 0x80) {
      out.push_back(U'\uFFFD');
      ++i;
      continue;
    }
    bool ok = i + extra < s.size();
    for (std::size_t k = 1; ok && k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      ok = (d & 0xC0) == 0x80;
      cp = (cp << 6) | (d & 0x3F);
    }
    out.push_back(ok ? cp : U'\uFFFD');
    i += ok ? extra + 1 : 1;
  }
  return out;
}

void fill(Image& img, int width, int height, const std::array<std::uint8_t, 3>& rgb) {
  img.width = width;
  img.height = height;
  img.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    img.rgba[i] = rgb[0];
    img.rgba[i + 1] = rgb[1];
    img.rgba[i + 2] = rgb[2];
    img.rgba[i + 3] = 255;
  }
}

// Copies `cell` (exactly w x h) into `out` at (x0, y0).
void blit(const Image& cell, int w, int h, Image& out, int x0, int y0, const std::string& what) {
  if (cell.width != w || cell.height != h ||
      cell.rgba.size() != static_cast<std::size_t>(w) * h * 4) {
    throw RenderError(what, "was rendered at " + std::to_string(cell.width) + "x" +
                                std::to_string(cell.height) + ", expected the cell size " +
                                std::to_string(w) + "x" + std::to_string(h));
  }
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  for (int y = 0; y < h; ++y) {
    std::copy_n(cell.rgba.data() + static_cast<std::size_t>(y) * row, row,
                out.rgba.data() + (static_cast<std::size_t>(y0 + y) * out.width + x0) * 4);
  }
}

struct Member {
  const synth::Animation* anim = nullptr;
  std::string label;  // drawn in its cell; also names it in errors ("member A")
};

RenderOptions cellRenderOptions(const ClipOptions& options) {
  RenderOptions r = options.render;
  r.width = options.encode.width;
  r.height = options.encode.height;
  return r;
}

FrameRendererFactory factoryOf(const ClipOptions& options) {
  return options.frame_renderer ? options.frame_renderer
                                : FrameRendererFactory(makeBodyFrameRenderer);
}

// Side by side (cols 2, rows 1) and grid (2 x 2): every member in its cell, all at once.
class TiledProducer : public FrameProducer {
 public:
  TiledProducer(const std::vector<Member>& members, int cols, const ClipOptions& options)
      : members_(members),
        cols_(cols),
        w_(options.encode.width),
        h_(options.encode.height),
        placement_(labelPlacement(w_, h_)),
        painter_(placement_.pixel_height) {
    const RenderOptions render = cellRenderOptions(options);
    const FrameRendererFactory factory = factoryOf(options);
    for (const Member& m : members_) renderers_.push_back(factory(*m.anim, render));
  }

  void produce(std::size_t k, Image& out) override {
    const int rows = static_cast<int>((members_.size() + static_cast<std::size_t>(cols_) - 1) /
                                      static_cast<std::size_t>(cols_));
    out.width = cols_ * w_;
    out.height = rows * h_;
    out.rgba.resize(static_cast<std::size_t>(out.width) * out.height * 4);
    for (std::size_t i = 0; i < members_.size(); ++i) {
      const std::size_t n = members_[i].anim->frames.size();
      renderers_[i]->render(std::min(k, n - 1), cell_);
      const int x0 = static_cast<int>(i % static_cast<std::size_t>(cols_)) * w_;
      const int y0 = static_cast<int>(i / static_cast<std::size_t>(cols_)) * h_;
      blit(cell_, w_, h_, out, x0, y0, "member " + members_[i].label);
      painter_.draw(out, members_[i].label, x0 + placement_.x, y0 + placement_.y);
    }
  }

 private:
  std::vector<Member> members_;
  int cols_, w_, h_;
  LabelPlacement placement_;
  LabelPainter painter_;
  std::vector<std::unique_ptr<FrameRenderer>> renderers_;
  Image cell_;
};

// Sequential: members one after another with grey gaps; one member renderer alive at a time.
class SequenceProducer : public FrameProducer {
 public:
  SequenceProducer(const std::vector<Member>& members, const std::vector<std::size_t>& starts,
                   const ClipOptions& options)
      : members_(members),
        starts_(starts),
        w_(options.encode.width),
        h_(options.encode.height),
        render_(cellRenderOptions(options)),
        factory_(factoryOf(options)),
        placement_(labelPlacement(w_, h_)),
        painter_(placement_.pixel_height) {}

  void produce(std::size_t k, Image& out) override {
    for (std::size_t i = 0; i < members_.size(); ++i) {
      const std::size_t n = members_[i].anim->frames.size();
      if (k < starts_[i] || k >= starts_[i] + n) continue;
      if (current_ != i) {
        renderer_.reset();  // one GL context at a time
        renderer_ = factory_(*members_[i].anim, render_);
        current_ = i;
      }
      renderer_->render(k - starts_[i], out);
      if (out.width != w_ || out.height != h_ ||
          out.rgba.size() != static_cast<std::size_t>(w_) * h_ * 4) {
        throw RenderError("member " + members_[i].label,
                          "was rendered at " + std::to_string(out.width) + "x" +
                              std::to_string(out.height) + ", expected " + std::to_string(w_) +
                              "x" + std::to_string(h_));
      }
      painter_.draw(out, members_[i].label, placement_.x, placement_.y);
      return;
    }
    fill(out, w_, h_, kGapGrey);  // between members
  }

 private:
  std::vector<Member> members_;
  std::vector<std::size_t> starts_;
  int w_, h_;
  RenderOptions render_;
  FrameRendererFactory factory_;
  LabelPlacement placement_;
  LabelPainter painter_;
  std::optional<std::size_t> current_;
  std::unique_ptr<FrameRenderer> renderer_;
};

void validateMembers(const std::vector<Member>& members, const ClipOptions& options) {
  validate(options.encode);
  for (const Member& m : members) {
    validateAnimation(*m.anim, options.encode.fps, "member " + m.label);
  }
}

void renderTiled(const std::vector<Member>& members, int cols, const ClipOptions& options,
                 const std::string& out_path) {
  validateMembers(members, options);
  const int rows = static_cast<int>((members.size() + static_cast<std::size_t>(cols) - 1) /
                                    static_cast<std::size_t>(cols));
  StreamSpec spec;
  spec.width = cols * options.encode.width;
  spec.height = rows * options.encode.height;
  if (spec.width > kMaxImageSize || spec.height > kMaxImageSize) {
    throw RenderError("composite", std::to_string(cols) + "x" + std::to_string(rows) +
                                       " cells of " + std::to_string(options.encode.width) + "x" +
                                       std::to_string(options.encode.height) + " make " +
                                       std::to_string(spec.width) + "x" +
                                       std::to_string(spec.height) + ", above the " +
                                       std::to_string(kMaxImageSize) + " limit");
  }
  for (const Member& m : members)
    spec.frame_count = std::max(spec.frame_count, m.anim->frames.size());
  spec.still_frame = stillFrameIndex(*members.front().anim);
  spec.audio = members.front().anim->speech.samples;  // the members share the utterance
  spec.audio_rate = members.front().anim->speech.sample_rate;
  streamFrames(
      spec, options,
      [&]() -> std::unique_ptr<FrameProducer> {
        return std::make_unique<TiledProducer>(members, cols, options);
      },
      out_path);
}

void renderSequence(const std::vector<Member>& members, const ClipOptions& options,
                    const std::string& out_path) {
  validateMembers(members, options);
  const int fps = options.encode.fps;
  const auto gap = static_cast<std::size_t>(std::lround(kGapSeconds * fps));
  std::vector<std::size_t> starts;
  std::size_t total = 0;
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (i > 0) total += gap;
    starts.push_back(total);
    total += members[i].anim->frames.size();
  }

  // Each member's speech from its first frame; silence elsewhere. All members must share one
  // sample rate (flite's is 16 kHz).
  StreamSpec spec;
  spec.width = options.encode.width;
  spec.height = options.encode.height;
  spec.frame_count = total;
  spec.still_frame = stillFrameIndex(*members.front().anim);  // within the first member
  std::optional<int> rate;
  for (const Member& m : members) {
    if (m.anim->speech.samples.empty()) continue;
    if (rate && *rate != m.anim->speech.sample_rate) {
      throw RenderError("member " + m.label,
                        "speech at " + std::to_string(m.anim->speech.sample_rate) +
                            " Hz, the others at " + std::to_string(*rate) + " Hz");
    }
    rate = m.anim->speech.sample_rate;
  }
  if (rate) {
    auto at = [&](std::size_t frame) {
      return static_cast<std::size_t>(static_cast<std::int64_t>(frame) * *rate / fps);
    };
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::vector<std::int16_t>& s = members[i].anim->speech.samples;
      if (s.empty()) continue;
      const std::size_t begin = at(starts[i]);
      const std::size_t end = at(starts[i] + members[i].anim->frames.size());  // not beyond it
      const std::size_t n = std::min(s.size(), end - begin);
      if (spec.audio.size() < begin + n) spec.audio.resize(begin + n, 0);
      std::copy_n(s.begin(), n, spec.audio.begin() + static_cast<std::ptrdiff_t>(begin));
    }
    spec.audio_rate = *rate;
  }
  streamFrames(
      spec, options,
      [&]() -> std::unique_ptr<FrameProducer> {
        return std::make_unique<SequenceProducer>(members, starts, options);
      },
      out_path);
}

}  // namespace

// --- labels ---------------------------------------------------------------------------------

LabelPlacement labelPlacement(int /*cell_width*/, int cell_height) {
  LabelPlacement p;
  p.pixel_height = std::max(12, cell_height / 10);
  p.x = p.y = std::max(2, cell_height / 40);
  return p;
}

struct LabelPainter::Impl {
  struct Mask {
    int width = 0, height = 0;
    std::vector<std::uint8_t> coverage;  // glyph coverage per box pixel, 0 = box colour
  };
  int pixel_height = 0;
  FtLibraryPtr library;
  FtFacePtr face;
  std::map<std::string, Mask> cache;

  const Mask& mask(const std::string& text);
};

LabelPainter::LabelPainter(int pixel_height) : impl_(std::make_unique<Impl>()) {
  if (pixel_height < 4 || pixel_height > 1024) {
    throw RenderError("label pixel height",
                      std::to_string(pixel_height) + " is out of range (4..1024)");
  }
  impl_->pixel_height = pixel_height;
  FT_Library lib = nullptr;
  if (const FT_Error e = FT_Init_FreeType(&lib)) {
    throw RenderError("FreeType", "initialisation failed (error " + std::to_string(e) + ")");
  }
  impl_->library.reset(lib);
  FT_Face face = nullptr;
  if (const FT_Error e = FT_New_Face(lib, GESTURELAB_FONT_FILE, 0, &face)) {
    throw RenderError(GESTURELAB_FONT_FILE, "cannot load the label font (FreeType error " +
                                                std::to_string(e) +
                                                "; Debian package fonts-dejavu-core)");
  }
  impl_->face.reset(face);
  if (const FT_Error e = FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_height))) {
    throw RenderError("FreeType", "cannot set the label font size to " +
                                      std::to_string(pixel_height) + " px (error " +
                                      std::to_string(e) + ")");
  }
}

LabelPainter::~LabelPainter() = default;

const LabelPainter::Impl::Mask& LabelPainter::Impl::mask(const std::string& text) {
  if (auto it = cache.find(text); it != cache.end()) return it->second;
  if (text.empty()) throw RenderError("label", "the text is empty");
  struct Placed {
    int x = 0, y = 0, width = 0, height = 0;  // bitmap position, baseline at y = 0
    std::vector<std::uint8_t> pixels;
  };
  std::vector<Placed> glyphs;
  int pen = 0;
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -(1 << 30), y1 = -(1 << 30);  // ink bounds
  for (const char32_t cp : decodeUtf8(text)) {
    if (const FT_Error e = FT_Load_Char(face.get(), cp, FT_LOAD_RENDER)) {
      throw RenderError("label '" + text + "'",
                        "FreeType cannot render a character (error " + std::to_string(e) + ")");
    }
    const FT_GlyphSlot g = face->glyph;
    const FT_Bitmap& bm = g->bitmap;
    if (bm.width > 0 && bm.rows > 0) {
      if (bm.pixel_mode != FT_PIXEL_MODE_GRAY) {
        throw RenderError("label '" + text + "'", "unexpected FreeType bitmap format");
      }
      Placed p;
      p.x = pen + g->bitmap_left;
      p.y = -g->bitmap_top;
      p.width = static_cast<int>(bm.width);
      p.height = static_cast<int>(bm.rows);
      p.pixels.resize(static_cast<std::size_t>(p.width) * p.height);
      for (int r = 0; r < p.height; ++r) {
        const unsigned char* row = bm.buffer + static_cast<std::ptrdiff_t>(r) * bm.pitch;
        std::copy_n(row, p.width, p.pixels.data() + static_cast<std::size_t>(r) * p.width);
      }
      x0 = std::min(x0, p.x);
      y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x + p.width);
      y1 = std::max(y1, p.y + p.height);
      glyphs.push_back(std::move(p));
    }
    pen += static_cast<int>(g->advance.x >> 6);
  }
  if (glyphs.empty()) throw RenderError("label '" + text + "'", "nothing visible to draw");
  const int pad = std::max(1, pixel_height / 4);
  Mask m;
  m.width = x1 - x0 + 2 * pad;
  m.height = y1 - y0 + 2 * pad;
  m.coverage.assign(static_cast<std::size_t>(m.width) * m.height, 0);
  for (const Placed& p : glyphs) {
    for (int r = 0; r < p.height; ++r) {
      for (int c = 0; c < p.width; ++c) {
        const int mx = p.x - x0 + pad + c, my = p.y - y0 + pad + r;
        std::uint8_t& dst = m.coverage[static_cast<std::size_t>(my) * m.width + mx];
        dst = std::max(dst, p.pixels[static_cast<std::size_t>(r) * p.width + c]);
      }
    }
  }
  return cache.emplace(text, std::move(m)).first->second;
}

LabelBox LabelPainter::measure(const std::string& text, int x, int y) {
  const Impl::Mask& m = impl_->mask(text);
  return LabelBox{x, y, m.width, m.height};
}

LabelBox LabelPainter::draw(Image& img, const std::string& text, int x, int y) {
  const Impl::Mask& m = impl_->mask(text);
  if (img.rgba.size() != static_cast<std::size_t>(img.width) * img.height * 4) {
    throw RenderError("label '" + text + "'", "malformed image");
  }
  for (int r = std::max(0, -y); r < m.height && y + r < img.height; ++r) {
    for (int c = std::max(0, -x); c < m.width && x + c < img.width; ++c) {
      const unsigned a = m.coverage[static_cast<std::size_t>(r) * m.width + c];
      std::uint8_t* px =
          img.rgba.data() + (static_cast<std::size_t>(y + r) * img.width + x + c) * 4;
      for (int ch = 0; ch < 3; ++ch) {
        const unsigned box = kLabelBoxColour[static_cast<std::size_t>(ch)];
        const unsigned ink = kLabelTextColour[static_cast<std::size_t>(ch)];
        px[ch] = static_cast<std::uint8_t>((box * (255 - a) + ink * a + 127) / 255);
      }
      px[3] = 255;
    }
  }
  return LabelBox{x, y, m.width, m.height};
}

// --- composites -----------------------------------------------------------------------------

void renderPaired(const synth::Animation& a, const synth::Animation& b, PairLayout layout,
                  const ClipOptions& options, const std::string& out_path) {
  const std::vector<Member> members = {{&a, "A"}, {&b, "B"}};
  if (layout == PairLayout::SideBySide) {
    renderTiled(members, 2, options, out_path);
  } else {
    renderSequence(members, options, out_path);
  }
}

void renderRanked(const std::array<const synth::Animation*, 4>& clips, RankLayout layout,
                  const ClipOptions& options, const std::string& out_path) {
  std::vector<Member> members;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    if (clips[i] == nullptr) {
      throw RenderError("ranked composite", "member " + std::to_string(i + 1) + " is missing");
    }
    members.push_back({clips[i], std::to_string(i + 1)});
  }
  if (layout == RankLayout::Grid) {
    renderTiled(members, 2, options, out_path);
  } else {
    renderSequence(members, options, out_path);
  }
}

}  // namespace gesturelab::render
