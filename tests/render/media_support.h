// Test support for the encoder, clip and composite suites: temporary folders, synthetic
// animations and frame renderers, and an independent look at produced files — decoding them
// back with libavformat/libavcodec, listing the top-level MP4 boxes, running ffprobe.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libswscale/swscale.h>
}

#include "render/clip.h"
#include "render/image.h"
#include "synth/animation.h"
#include "tests/temp_dir.h"

namespace gesturelab::render::testing {

namespace fs = std::filesystem;

using gesturelab::testing::TempDir;

// --- synthetic inputs -----------------------------------------------------------------------

// A tone of `seconds` at `rate` Hz (16-bit mono), amplitude `amp` of full scale.
inline std::vector<std::int16_t> tone(double seconds, int rate = 16000, double hz = 440,
                                      double amp = 0.5) {
  std::vector<std::int16_t> s(static_cast<std::size_t>(std::llround(seconds * rate)));
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i] = static_cast<std::int16_t>(
        std::lround(amp * 32767 * std::sin(2 * std::numbers::pi * hz * i / rate)));
  }
  return s;
}

// An animation of `frames` frames at `fps` with one word: what the pipeline needs (no
// skeleton: use it with a synthetic FrameRenderer). Speech samples: a tone over the whole
// duration when with_audio.
inline synth::Animation syntheticAnimation(int frames, int fps = 25, bool with_audio = true) {
  synth::Animation a;
  a.fps = fps;
  a.duration = static_cast<double>(frames) / fps;
  a.utterance = "synthetic";
  synth::SpokenWord w;
  w.text = "hello";
  w.start = 0;
  w.end = a.duration;
  w.stress_time = a.duration / 2;
  a.speech.words.push_back(w);
  a.speech.duration = a.duration;
  a.speech.sample_rate = 16000;
  if (with_audio) a.speech.samples = tone(a.duration);
  for (int k = 0; k < frames; ++k) {
    synth::AnimationFrame f;
    f.t = static_cast<double>(k) / fps;
    a.frames.push_back(f);
  }
  return a;
}

using Rgb = std::array<std::uint8_t, 3>;

// A FrameRenderer that paints frame k of an animation in one colour: R and G from `colours`
// (keyed by the animation's address: which member this is), B = k mod 256 (which frame).
class SolidRenderer : public FrameRenderer {
 public:
  SolidRenderer(Rgb colour, int w, int h) : colour_(colour), w_(w), h_(h) {}
  void render(std::size_t k, Image& out) override {
    out.width = w_;
    out.height = h_;
    out.rgba.resize(static_cast<std::size_t>(w_) * h_ * 4);
    for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
      out.rgba[i] = colour_[0];
      out.rgba[i + 1] = colour_[1];
      out.rgba[i + 2] = static_cast<std::uint8_t>(k % 256);
      out.rgba[i + 3] = 255;
    }
  }

 private:
  Rgb colour_;
  int w_, h_;
};

inline FrameRendererFactory solidFactory(std::map<const synth::Animation*, Rgb> colours) {
  return [colours](const synth::Animation& a, const RenderOptions& r) {
    return std::make_unique<SolidRenderer>(colours.at(&a), r.width, r.height);
  };
}

// A moving gradient (frame k differs from frame k + 1 everywhere).
inline Image gradientFrame(int w, int h, int k) {
  Image img{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &img.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      p[0] = static_cast<std::uint8_t>((x * 255) / w);
      p[1] = static_cast<std::uint8_t>((y * 255) / h);
      p[2] = static_cast<std::uint8_t>((x + y + 6 * k) % 256);
      p[3] = 255;
    }
  }
  return img;
}

inline const std::uint8_t* pixel(const Image& img, int x, int y) {
  return &img.rgba[(static_cast<std::size_t>(y) * img.width + x) * 4];
}

// --- reading produced files back ------------------------------------------------------------

struct StreamInfo {
  int count = 0;       // streams of this type in the file
  std::string codec;   // "h264", "aac"
  std::string format;  // pixel or sample format name
  int width = 0, height = 0;
  AVRational avg_frame_rate{0, 1};
  int sample_rate = 0, channels = 0;
  double start = NAN;             // first decoded frame's pts, seconds
  double duration = NAN;          // stream duration, seconds
  std::int64_t decoded = 0;       // video: frames; audio: samples
  std::vector<std::int64_t> pts;  // video: decoded frame pts in frame units (1/fps)
};

struct MediaInfo {
  double duration = NAN;  // container, seconds
  StreamInfo video, audio;
  std::vector<double> audio_rms_per_10ms;  // decoded audio, mono mix
};

// Decodes every packet of `path` with libavformat/libavcodec. on_frame gets each decoded video
// frame converted to RGBA (in presentation order), with its index.
inline MediaInfo probeMedia(const std::string& path,
                            const std::function<void(int, const Image&)>& on_frame = {}) {
  MediaInfo info;
  AVFormatContext* raw = nullptr;
  if (avformat_open_input(&raw, path.c_str(), nullptr, nullptr) < 0) {
    ADD_FAILURE() << "libavformat cannot open " << path;
    return info;
  }
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> fmt(
      raw, [](AVFormatContext* f) { avformat_close_input(&f); });
  if (avformat_find_stream_info(fmt.get(), nullptr) < 0) ADD_FAILURE() << "no stream info";
  info.duration = fmt->duration == AV_NOPTS_VALUE ? NAN : fmt->duration / double(AV_TIME_BASE);

  struct Dec {
    std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> ctx{
        nullptr, [](AVCodecContext* c) { avcodec_free_context(&c); }};
    AVStream* st = nullptr;
  };
  std::map<int, Dec> decs;
  for (unsigned i = 0; i < fmt->nb_streams; ++i) {
    AVStream* st = fmt->streams[i];
    StreamInfo* s = st->codecpar->codec_type == AVMEDIA_TYPE_VIDEO   ? &info.video
                    : st->codecpar->codec_type == AVMEDIA_TYPE_AUDIO ? &info.audio
                                                                     : nullptr;
    if (s == nullptr) continue;
    ++s->count;
    s->codec = avcodec_get_name(st->codecpar->codec_id);
    s->width = st->codecpar->width;
    s->height = st->codecpar->height;
    s->avg_frame_rate = st->avg_frame_rate;
    s->sample_rate = st->codecpar->sample_rate;
    s->channels = st->codecpar->ch_layout.nb_channels;
    s->duration = st->duration == AV_NOPTS_VALUE ? NAN : st->duration * av_q2d(st->time_base);
    if (st->codecpar->codec_type == AVMEDIA_TYPE_VIDEO) {
      const char* n = av_get_pix_fmt_name(static_cast<AVPixelFormat>(st->codecpar->format));
      s->format = n ? n : "?";
    } else {
      const char* n = av_get_sample_fmt_name(static_cast<AVSampleFormat>(st->codecpar->format));
      s->format = n ? n : "?";
    }
    const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
    if (codec == nullptr) continue;
    Dec d;
    d.ctx.reset(avcodec_alloc_context3(codec));
    avcodec_parameters_to_context(d.ctx.get(), st->codecpar);
    d.ctx->pkt_timebase = st->time_base;
    if (avcodec_open2(d.ctx.get(), codec, nullptr) < 0) continue;
    d.st = st;
    decs.emplace(static_cast<int>(i), std::move(d));
  }

  std::unique_ptr<AVPacket, void (*)(AVPacket*)> pkt(av_packet_alloc(),
                                                     [](AVPacket* p) { av_packet_free(&p); });
  std::unique_ptr<AVFrame, void (*)(AVFrame*)> frame(av_frame_alloc(),
                                                     [](AVFrame* f) { av_frame_free(&f); });
  std::vector<float> mono;  // decoded audio
  Image rgba;
  auto drain = [&](Dec& d) {
    while (avcodec_receive_frame(d.ctx.get(), frame.get()) >= 0) {
      const double tb = av_q2d(d.st->time_base);
      const std::int64_t ts = frame->best_effort_timestamp;
      if (d.ctx->codec_type == AVMEDIA_TYPE_VIDEO) {
        StreamInfo& s = info.video;
        if (s.decoded == 0) s.start = ts * tb;
        const double fps = av_q2d(d.st->avg_frame_rate);
        s.pts.push_back(std::llround(ts * tb * fps));
        if (on_frame) {
          rgba.width = frame->width;
          rgba.height = frame->height;
          rgba.rgba.resize(static_cast<std::size_t>(frame->width) * frame->height * 4);
          SwsContext* sws = sws_getContext(
              frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
              frame->height, AV_PIX_FMT_RGBA, SWS_BICUBIC, nullptr, nullptr, nullptr);
          std::uint8_t* dst[1] = {rgba.rgba.data()};
          const int stride[1] = {frame->width * 4};
          sws_scale(sws, frame->data, frame->linesize, 0, frame->height, dst, stride);
          sws_freeContext(sws);
          on_frame(static_cast<int>(s.decoded), rgba);
        }
        ++s.decoded;
      } else {
        StreamInfo& s = info.audio;
        if (s.decoded == 0) s.start = ts * tb;
        s.decoded += frame->nb_samples;
        if (frame->format == AV_SAMPLE_FMT_FLTP) {
          const auto* p = reinterpret_cast<const float*>(frame->data[0]);
          mono.insert(mono.end(), p, p + frame->nb_samples);
        }
      }
      av_frame_unref(frame.get());
    }
  };
  while (av_read_frame(fmt.get(), pkt.get()) >= 0) {
    auto it = decs.find(pkt->stream_index);
    if (it != decs.end() && avcodec_send_packet(it->second.ctx.get(), pkt.get()) >= 0) {
      drain(it->second);
    }
    av_packet_unref(pkt.get());
  }
  for (auto& [index, d] : decs) {
    avcodec_send_packet(d.ctx.get(), nullptr);
    drain(d);
  }
  if (info.audio.sample_rate > 0) {
    const auto hop = static_cast<std::size_t>(info.audio.sample_rate / 100);
    for (std::size_t i = 0; i + hop <= mono.size(); i += hop) {
      double sum = 0;
      for (std::size_t j = i; j < i + hop; ++j) sum += mono[j] * mono[j];
      info.audio_rms_per_10ms.push_back(std::sqrt(sum / hop));
    }
  }
  return info;
}

// The four-character types of the file's top-level MP4 boxes, in file order.
inline std::vector<std::string> topLevelBoxes(const std::string& path) {
  std::vector<std::string> types;
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  std::uint64_t pos = 0;
  while (pos + 8 <= size) {
    in.seekg(static_cast<std::streamoff>(pos));
    unsigned char h[16] = {};
    in.read(reinterpret_cast<char*>(h), 8);
    std::uint64_t box = (std::uint64_t(h[0]) << 24) | (h[1] << 16) | (h[2] << 8) | h[3];
    types.emplace_back(reinterpret_cast<char*>(h + 4), 4);
    if (box == 1) {  // 64-bit size follows
      in.read(reinterpret_cast<char*>(h + 8), 8);
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    } else if (box == 0) {  // to the end of the file
      box = size - pos;
    }
    if (box < 8) break;
    pos += box;
  }
  return types;
}

// Runs a shell command; returns its exit status and what it printed (stdout and stderr).
inline std::pair<int, std::string> runCommand(const std::string& command) {
  std::string output;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return {-1, "popen failed"};
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

inline std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The checks every produced MP4 must pass: one H.264 yuv420p stream at
// `fps`, frame count, pts 0..n-1, container duration; with audio: one AAC stream at 48 kHz
// starting at 0 (within one AAC frame) lasting `audio_seconds` (within one video frame); the
// index before the media data; ffprobe accepts it.
inline MediaInfo expectWellFormedMp4(const std::string& path, int width, int height,
                                     std::int64_t frames, int fps, double audio_seconds,
                                     const std::function<void(int, const Image&)>& on_frame = {}) {
  const MediaInfo m = probeMedia(path, on_frame);
  const double frame = 1.0 / fps;
  EXPECT_EQ(m.video.count, 1);
  EXPECT_EQ(m.video.codec, "h264");
  EXPECT_EQ(m.video.format, "yuv420p");
  EXPECT_EQ(m.video.width, width);
  EXPECT_EQ(m.video.height, height);
  EXPECT_EQ(m.video.avg_frame_rate.num, fps);
  EXPECT_EQ(m.video.avg_frame_rate.den, 1);
  EXPECT_EQ(m.video.decoded, frames);
  std::vector<std::int64_t> expected_pts(static_cast<std::size_t>(frames));
  for (std::int64_t k = 0; k < frames; ++k) expected_pts[static_cast<std::size_t>(k)] = k;
  EXPECT_EQ(m.video.pts, expected_pts);
  EXPECT_NEAR(m.video.start, 0.0, 1e-9);
  EXPECT_NEAR(m.video.duration, static_cast<double>(frames) / fps, 1e-6);
  const double media = std::max(static_cast<double>(frames) / fps, audio_seconds);
  EXPECT_NEAR(m.duration, media, frame);
  if (audio_seconds > 0) {
    EXPECT_EQ(m.audio.count, 1);
    EXPECT_EQ(m.audio.codec, "aac");
    EXPECT_EQ(m.audio.sample_rate, 48000);
    EXPECT_EQ(m.audio.channels, 1);
    EXPECT_NEAR(m.audio.start, 0.0, 1024.0 / 48000 + 1e-9);
    EXPECT_NEAR(static_cast<double>(m.audio.decoded) / 48000, audio_seconds, frame);
    EXPECT_NEAR(m.audio.duration, audio_seconds, frame);
  } else {
    EXPECT_EQ(m.audio.count, 0);
  }
  const std::vector<std::string> boxes = topLevelBoxes(path);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  EXPECT_NE(moov, boxes.end());
  EXPECT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin()) << "the index must precede the media data";
  const auto [rc, out] =
      runCommand("ffprobe -v error -i '" + path + "' -show_entries format=duration -of csv=p=0");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out.find_first_not_of("0123456789.\n"), std::string::npos)
      << "ffprobe complained: " << out;
  return m;
}

}  // namespace gesturelab::render::testing
