// The render layer's limits, each defined once: every place that checks an image or frame size,
// a frame rate, a sample count or a quality setting uses these (and help texts are built from
// them).
#pragma once

#include <cstddef>

namespace gesturelab::render {

// Image and frame sizes, pixels per side. kMaxImageSize bounds every frame, composite, still and
// contact sheet; kMinImageSize is the smallest image (the renderer also needs even sides);
// kMinVideoSize is the smallest encoded video frame (H.264 yuv420p, even sides).
inline constexpr int kMinImageSize = 1;
inline constexpr int kMaxImageSize = 8192;
inline constexpr int kMinVideoSize = 16;

// Video frame rate, frames per second (closed range).
inline constexpr int kMinVideoFps = 1;
inline constexpr int kMaxVideoFps = 120;

// x264 constant rate factor (closed range; 0 is lossless, larger is smaller and worse).
inline constexpr int kMinCrf = 0;
inline constexpr int kMaxCrf = 51;

// Multisample count of the renderer: 0 or 1 render without multisampling; the upper bound is the
// GL implementation's GL_MAX_SAMPLES.
inline constexpr int kMinSamples = 0;

}  // namespace gesturelab::render
