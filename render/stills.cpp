#include "render/stills.h"

#include <algorithm>
#include <cstdio>

#include "render/clip.h"
#include "render/composite.h"
#include "render/error.h"

namespace gesturelab::render {

void writeContactSheet(const synth::Animation& anim, const RenderOptions& render, int columns,
                       int thumb_width, const std::string& png_path) {
  struct End {
    double t;
    std::size_t frame;
    std::string caption;
  };
  std::vector<End> ends;
  for (const synth::AnimatedGesture& g : anim.gestures) {
    for (double t : g.stroke_ends) {
      char caption[128];
      std::snprintf(caption, sizeof caption, "%s  %.2f s", g.prototype.c_str(), t);
      ends.push_back({t, frameIndexAt(anim, t), caption});
    }
  }
  if (ends.empty() || anim.frames.empty())
    throw RenderError("contact sheet", "the animation has no stroke end to show");
  std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) { return a.t < b.t; });

  const std::unique_ptr<FrameRenderer> renderer = makeBodyFrameRenderer(anim, render);
  std::vector<Image> stills(ends.size());
  std::vector<std::string> captions;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    renderer->render(ends[i].frame, stills[i]);
    captions.push_back(ends[i].caption);
  }
  Image sheet = contactSheet(stills, captions, columns, thumb_width);
  const ContactSheetLayout layout =
      contactSheetLayout(static_cast<int>(stills.size()), stills[0].width, stills[0].height,
                         columns, thumb_width, true);
  LabelPainter painter(kContactSheetCaptionHeight - 8);
  for (std::size_t i = 0; i < layout.captions.size(); ++i)
    painter.draw(sheet, captions[i], layout.captions[i].x + 2, layout.captions[i].y + 2);
  writePng(sheet, png_path);
}

}  // namespace gesturelab::render
