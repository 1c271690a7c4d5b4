// Composite stimuli for the study: paired videos (forced choice: A and B) and ranked videos
// (four clips labelled 1-4), streamed through the same pipeline as clips (render/clip.h).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "render/clip.h"
#include "render/image.h"
#include "synth/animation.h"

namespace gesturelab::render {

enum class PairLayout {
  SideBySide,  // A | B, each labelled ("A" left, "B" right); output 2W x H
  Sequential,  // A, then kGapSeconds of grey, then B (each labelled); output W x H
};
enum class RankLayout {
  Grid,        // 2 x 2 labelled 1 (top left), 2 (top right), 3 (bottom left), 4; output 2W x 2H
  Sequential,  // 1, grey gap, 2, gap, 3, gap, 4 (each labelled); output W x H
};

// W x H, the cell size, is options.encode.width x height; each member is rendered at it.
// Timing: a cell of a side-by-side or grid composite shows member frame min(k, n_member - 1)
// at output frame k (a shorter member holds its last frame); the composite has the longest
// member's frame count. Sequential composites have sum(n_i) + (members - 1) x gap frames, where
// gap = round(kGapSeconds x fps).
// Audio: side by side and grid carry the first member's speech (the members share the
// utterance); sequential ones carry each member's speech from its first frame, silence between.
// Members are validated like clips (RenderError naming "member A", "member 3", ...), nothing is
// written on error. options.still_path, if set, gets the composite frame at the first member's
// first stroke end (stillFrameIndex).
// Renderers: options.frame_renderer makes each member's (the stimulus builder passes decoded
// clips, makeDecodedFrameRenderer, which need no GL). Left empty, each member is drawn by a body
// renderer of its own (makeBodyFrameRenderer: its own GL context), made, used and destroyed on
// this call's render thread; a tiled composite holds one per member at a time, a sequential one a
// single one. Nothing of ours is shared between calls (Mesa shares its screen between contexts and
// locks it), so several workers may render composites at once, each getting the frames a lone
// call gets (tested, under ASan and TSan too).
void renderPaired(const synth::Animation& a, const synth::Animation& b, PairLayout layout,
                  const ClipOptions& options, const std::string& out_path);
void renderRanked(const std::array<const synth::Animation*, 4>& clips, RankLayout layout,
                  const ClipOptions& options, const std::string& out_path);

inline constexpr double kGapSeconds = 1.0;  // between sequential members
inline constexpr std::array<std::uint8_t, 3> kGapGrey = {128, 128, 128};
inline constexpr std::array<std::uint8_t, 3> kLabelBoxColour = {24, 24, 24};      // opaque box
inline constexpr std::array<std::uint8_t, 3> kLabelTextColour = {255, 255, 255};  // glyphs

// Pixel rectangle (x, y = top-left, y down).
struct LabelBox {
  int x = 0, y = 0, width = 0, height = 0;
};

// Where a cell's label goes, relative to the cell's top-left corner, and its glyph size.
struct LabelPlacement {
  int pixel_height = 0;  // FreeType pixel size
  int x = 0, y = 0;      // top-left of the label box
};
// pixel_height = max(12, H / 10); the box sits max(2, H / 40) pixels in from the top-left.
LabelPlacement labelPlacement(int cell_width, int cell_height);

// Draws text labels with FreeType in DejaVu Sans Bold (fonts-dejavu-core): white glyphs
// (anti-aliased) on an opaque dark box that fits the ink plus a padding of pixel_height / 4.
// Glyph masks are cached per text. Not thread-safe; cheap to make one per thread.
class LabelPainter {
 public:
  // Throws RenderError when the font cannot be loaded or pixel_height is not in 4..1024.
  explicit LabelPainter(int pixel_height);
  ~LabelPainter();
  LabelPainter(const LabelPainter&) = delete;
  LabelPainter& operator=(const LabelPainter&) = delete;

  // Paints the label box with its top-left corner at (x, y) (clipped to the image) and returns
  // the box. `text` is UTF-8; RenderError if it is empty or has no glyph in the font.
  LabelBox draw(Image& img, const std::string& text, int x, int y);
  // The box draw() would paint at (x, y).
  LabelBox measure(const std::string& text, int x = 0, int y = 0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gesturelab::render
