// Reading back the video frames of an MP4 this program wrote (H.264 yuv420p, BT.601 limited
// range, render/encoder.h), in order, as RGBA: what a composite shows in a cell when its member
// clip is already encoded, instead of rendering the member again (render/composite.h,
// ClipOptions::frame_renderer). Decoding a 320x240 frame costs a fraction of rendering it.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "render/clip.h"
#include "render/image.h"

namespace gesturelab::render {

// Decodes the first video stream of an MP4 frame by frame (one decoding thread). Throws
// RenderError naming the file when it cannot be opened or decoded.
class Mp4FrameReader {
 public:
  explicit Mp4FrameReader(const std::string& path);
  ~Mp4FrameReader();
  Mp4FrameReader(const Mp4FrameReader&) = delete;
  Mp4FrameReader& operator=(const Mp4FrameReader&) = delete;

  // The next frame in presentation order into `out` (RGBA, the stream's size); false after the
  // last one.
  bool next(Image& out);
  int width() const;
  int height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// yuv420p (BT.601 limited range, chroma at the centre of each 2x2 block: each chroma sample
// covers its block) -> RGBA, A = 255: R = 1.164 (Y - 16) + 1.596 (Cr - 128),
// G = 1.164 (Y - 16) - 0.813 (Cr - 128) - 0.391 (Cb - 128), B = 1.164 (Y - 16) + 2.018 (Cb - 128),
// rounded and clamped to 0..255 (ITU-R BT.601, the inverse of render/yuv.h's conversion).
void yuv420ToRgba(const std::uint8_t* y, int y_stride, const std::uint8_t* cb, int cb_stride,
                  const std::uint8_t* cr, int cr_stride, int width, int height, Image& out);

// A FrameRenderer that shows the frames of an encoded clip: frame k of `path` (k may repeat or
// advance, never go back: the composites' tiled and sequential timing). The clip must have at
// least `frames` frames at width x height (RenderError otherwise, when a missing frame is asked
// for).
std::unique_ptr<FrameRenderer> makeDecodedFrameRenderer(const std::string& path, int width,
                                                        int height);

}  // namespace gesturelab::render
