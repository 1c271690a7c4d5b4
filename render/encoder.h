// MP4 writer: H.264 (libx264, yuv420p) video and AAC speech audio, index at the front
// ("faststart") so that browsers can stream the file. Built on libavformat/libavcodec,
// render/yuv.h (RGBA -> yuv420p) and libswresample (speech rate -> audio_rate).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/error.h"
#include "render/image.h"
#include "render/limits.h"

namespace gesturelab::render {

// x264's frame threads, fixed so that a clip's bytes do not depend on the machine's CPU count or
// the process's affinity (x264's automatic count is 1.5 x the CPUs it may use: 3 on 2 cores).
inline constexpr int kX264Threads = 3;

struct EncodeOptions {
  // Pixels; even, kMinVideoSize..kMaxImageSize (render/limits.h; yuv420p halves both).
  int width = 640, height = 480;
  int fps = 25;  // frames per second, kMinVideoFps..kMaxVideoFps; time base 1/fps
  int crf = 23;  // x264 constant rate factor, kMinCrf (lossless) .. kMaxCrf
  std::string preset = "veryfast";  // an x264 preset name (ultrafast .. placebo)
  int audio_rate = 48000;           // AAC sample rate, Hz (one of the AAC rates, 8000..96000)
};

// Throws RenderError whose subject() is "encode option <field>" (width, height, fps, crf,
// preset, audio_rate) and whose message gives the value and its allowed range.
void validate(const EncodeOptions& options);

// The x264 preset names accepted by validate(), fastest first.
const std::vector<std::string>& x264Presets();

// Loads the libav libraries (once per process; render/libav_api.h), which the first Mp4Writer
// or Mp4FrameReader would otherwise do: a caller with a thread that would wait anyway calls it
// there. Throws RenderError (subject "libav") when they cannot be loaded.
void loadEncoderLibraries();

// Writes one MP4 file. The data goes to a base::AtomicFile (an unnamed temporary in the folder of
// `path`); finish() puts it in place of `path`. A writer destroyed without finish() (an
// exception, a cancelled render) discards the temporary, so nothing is ever left under `path`
// that is not complete, and an existing file there stays as it was.
//
// Timestamps: video frame k has pts k in the time base 1/fps (exact, constant frame rate);
// audio sample n has pts n in 1/audio_rate. Both start at t = 0; the MP4 edit lists hide the
// encoders' priming (x264's B-frame delay, AAC's 1024-sample priming).
//
// Use: construct, writeAudio() once (only if with_audio, before the first video frame),
// writeVideoFrame() per frame, finish(). Not thread-safe: use it from one thread at a time.
class Mp4Writer {
 public:
  // Validates `options`, opens the temporary file (RenderError if the directory of `path` is
  // missing or not writable) and writes the header. with_audio adds a mono AAC stream.
  Mp4Writer(const std::string& path, const EncodeOptions& options, bool with_audio);
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // `rgba` must be width x height (RenderError otherwise). Frame k (0-based call count) gets
  // pts k.
  void writeVideoFrame(const Image& rgba);

  // The whole speech waveform (mono 16-bit PCM at `sample_rate` Hz, starting at t = 0):
  // resampled to audio_rate, AAC-encoded now and kept as packets (~12 KB per second) that are
  // interleaved with the video packets by time as those are written.
  void writeAudio(const std::vector<std::int16_t>& mono, int sample_rate);

  // Flushes both encoders, writes the remaining audio and the trailer (the faststart pass moves
  // the index before the media data), closes the file and puts it in place of `path`.
  void finish();

  // Number of video frames written so far.
  std::int64_t framesWritten() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes raw RGBA frames back to back (no header), e.g. for `ffmpeg -f rawvideo -pix_fmt rgba`.
// Same temporary-file discipline as Mp4Writer.
class RawWriter {
 public:
  RawWriter(const std::string& path, int width, int height);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  void writeVideoFrame(const Image& rgba);
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gesturelab::render
