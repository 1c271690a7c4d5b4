// One animation -> one MP4 clip (or raw RGBA frames), streamed: a render thread renders frames
// into a bounded queue and an encoder thread (at a lower priority) encodes them, so at most
// frameQueueCapacity() frames exist at a time, whatever the clip's length.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/encoder.h"
#include "render/error.h"
#include "render/image.h"
#include "render/renderer.h"
#include "synth/animation.h"
#include "synth/speech.h"

namespace gesturelab::render {

// Renders the frames of one animation at one size. Created, used and destroyed on the render
// thread (an OSMesa context lives on one thread).
class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // Frame k (0 <= k < animation.frames.size()) into `out`, which it sets to the size it was made
  // for (out may hold a previous frame's pixels; its buffer is reused).
  virtual void render(std::size_t k, Image& out) = 0;
};

// Makes the renderer of `animation` at render.width x render.height. `animation` outlives it.
using FrameRendererFactory = std::function<std::unique_ptr<FrameRenderer>(
    const synth::Animation& animation, const RenderOptions& render)>;

// The body renderer (BodyRenderer on OSMesa), the mouth driven by mouthOpenAt().
std::unique_ptr<FrameRenderer> makeBodyFrameRenderer(const synth::Animation& animation,
                                                     const RenderOptions& render);

struct ClipOptions {
  // encode.width x encode.height is the size of one clip (for composites: of one cell);
  // render.width / render.height are set from it, the other render fields are used as given.
  EncodeOptions encode;
  RenderOptions render;
  std::string raw_path;    // if set: raw RGBA frames (no header) go here and no MP4 is written
  std::string still_path;  // if set: PNG of the frame at the first stroke end (stillFrameIndex)
  FrameRendererFactory frame_renderer;  // empty: makeBodyFrameRenderer (tests inject others)
};

// The mouth envelope's constants (see mouthOpenAt).
inline constexpr double kMouthWindow = 0.040;     // s, the RMS window, centred on t
inline constexpr double kMouthHop = 0.010;        // s between envelope samples
inline constexpr double kMouthPercentile = 0.95;  // the RMS that opens the mouth fully
inline constexpr double kMouthPhoneBase = 0.3;    // phone-based opening over speech phones
inline constexpr double kMouthVowelSwing = 0.7;   // added over a vowel, as sin(pi u)

// The mouth opening, 0 (closed) .. 1, at time t (seconds) of the speech: the RMS of the
// waveform over a kMouthWindow (40 ms) window centred on t, normalised by the kMouthPercentile
// (95th) percentile of that RMS over the utterance (sampled every kMouthHop, 10 ms) and clamped
// to [0, 1]. Without samples (speech synthesized with audio off) a phone-based substitute:
// kMouthPhoneBase + kMouthVowelSwing sin(pi u) (0.3 + 0.7 sin(pi u)) over a vowel (u = 0..1
// across the phone), kMouthPhoneBase over other speech phones, 0 in pauses.
double mouthOpenAt(const synth::SpeechTiming& speech, double t);

// mouthOpenAt() with the envelope computed once (use this per frame).
class MouthEnvelope {
 public:
  explicit MouthEnvelope(const synth::SpeechTiming& speech);
  double at(double t) const;

 private:
  const synth::SpeechTiming* speech_;
  std::vector<double> env_;  // normalised RMS per kMouthHop; empty: phone-based
};

// Writes the clip of `anim` to out_path (MP4: H.264 + AAC of anim.speech.samples when those are
// non-empty), or to options.raw_path. Validates everything first (no words, no frames, frame
// rate other than options.encode.fps, bad options, unwritable output -> RenderError, nothing
// written). Frame count = anim.frames.size() (= ceil(duration * fps)); frame k shows
// anim.frames[k] at pts k / fps; the audio starts at t = 0 with frame 0.
void renderClip(const synth::Animation& anim, const ClipOptions& options,
                const std::string& out_path);

// renderClip() of an animation still to be made (by synthesis with flite, say), returned when
// the clip is written: the body renderer for `skeleton` is set up on a thread of its own — GL
// context, buffers, and the shaders, which llvmpipe compiles at a first frame — while
// make_animation() runs on the calling thread. An animation on another skeleton gets a renderer
// of its own, and with options.frame_renderer set nothing is prepared. make_animation()'s
// exceptions come out as they are (nothing written), before any of the renderer's.
synth::Animation renderClip(const synth::Skeleton& skeleton,
                            const std::function<synth::Animation()>& make_animation,
                            const ClipOptions& options, const std::string& out_path);

// The frame nearest time t (seconds) of `anim`, clamped to its frames; 0 when it has none.
std::size_t frameIndexAt(const synth::Animation& anim, double t);

// The frame the still shows: the first stroke end (earliest over the gestures), rounded to a
// frame; the middle frame when there is no gesture.
std::size_t stillFrameIndex(const synth::Animation& anim);

// --- the streaming pipeline shared by clips and composites ---------------------------------

// Frames in flight at most for frames of width x height: about 32 MB of them, 8 to 24 (at
// 640x480, 24: about a second of video, so the render thread keeps going while the writer opens
// and encodes the speech).
std::size_t frameQueueCapacity(int width, int height);

// Produces the output frames in order, on the render thread (made there, destroyed there).
class FrameProducer {
 public:
  virtual ~FrameProducer() = default;
  // Output frame k (called for k = 0, 1, ..., frame_count - 1) into `out` (a reused buffer of
  // any previous size; the producer sets width, height and every pixel).
  virtual void produce(std::size_t k, Image& out) = 0;
};

struct StreamSpec {
  int width = 0, height = 0;        // output frame size
  std::size_t frame_count = 0;      // > 0
  std::vector<std::int16_t> audio;  // mono PCM from t = 0; empty: no audio stream
  int audio_rate = 16000;           // Hz, of `audio`
  std::size_t still_frame = 0;      // frame saved to options.still_path, if that is set
};

// Opens the output (options.raw_path, else out_path as MP4 at spec's size with options.encode's
// codec settings), starts the render thread that calls make_producer() and then produce(k) for
// every k, encodes them on an encoder thread whose nice value (and its x264 threads') is 10
// above the caller's, and commits the output(s) on the calling thread only when all went well.
// An exception on either thread stops both and is rethrown here; nothing is left on disk.
void streamFrames(const StreamSpec& spec, const ClipOptions& options,
                  const std::function<std::unique_ptr<FrameProducer>()>& make_producer,
                  const std::string& out_path);

// Checks that `anim` can be rendered at `fps` (RenderError naming `what`, e.g. "clip" or
// "member B"): words, frames, frame rate, speech sample rate.
void validateAnimation(const synth::Animation& anim, int fps, const std::string& what);

}  // namespace gesturelab::render
