// MP4 writer on libavformat/libavcodec, following FFmpeg's doc/examples/mux.c and
// encode_video.c: one struct per output stream (codec context, frame, packet, resampler), the
// send-frame / receive-packet loop that stops on EAGAIN / EOF, a null frame to flush, timestamps
// rescaled from the codec to the stream time base, AVFMT_GLOBALHEADER honoured, the trailer written
// before the file is closed. Unlike the examples, errors become RenderError with av_strerror's
// text, and every C handle has an RAII deleter.
#include "render/encoder.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string_view>

#include "render/file_io.h"
#include "render/libav_api.h"
#include "render/limits.h"
#include "render/yuv.h"

namespace gesturelab::render {
namespace {

// --- RAII for the libav handles -------------------------------------------------------------

struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwrDeleter {
  void operator()(SwrContext* s) const { swr_free(&s); }
};
// Closes the file (if the muxer opened one) and frees the muxer with its streams.
struct FormatContextDeleter {
  void operator()(AVFormatContext* f) const {
    if (f->pb != nullptr && (f->oformat->flags & AVFMT_NOFILE) == 0) avio_closep(&f->pb);
    avformat_free_context(f);
  }
};

using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using SwrPtr = std::unique_ptr<SwrContext, SwrDeleter>;
using FormatContextPtr = std::unique_ptr<AVFormatContext, FormatContextDeleter>;

std::string avErrorText(int err) {
  std::array<char, AV_ERROR_MAX_STRING_SIZE> buf{};
  if (av_strerror(err, buf.data(), buf.size()) < 0) {
    std::snprintf(buf.data(), buf.size(), "error %d", err);
  }
  return buf.data();
}

// The libav components whose failures the writers report as RenderError subjects.
constexpr const char* kMuxer = "MP4 muxer";         // libavformat
constexpr const char* kVideoCodec = "libx264";      // libavcodec's H.264 encoder
constexpr const char* kAudioCodec = "AAC encoder";  // libavcodec's native AAC encoder
constexpr const char* kResampler = "libswresample";
constexpr int kResampleBlock = 4096;  // input samples per swr_convert call
// Output samples beyond the expected count that the resampler may write before the cut.
constexpr int kResampleSlack = 256;

// Throws RenderError(component, "<what>: <libav's text>") for a negative libav return code.
int check(int ret, const std::string& component, const std::string& what) {
  if (ret < 0) throw RenderError(component, what + ": " + avErrorText(ret));
  return ret;
}

FramePtr allocFrame() {
  FramePtr f(av_frame_alloc());
  if (!f) throw RenderError("encoder", "out of memory allocating a frame");
  return f;
}

PacketPtr allocPacket() {
  PacketPtr p(av_packet_alloc());
  if (!p) throw RenderError("encoder", "out of memory allocating a packet");
  return p;
}

CodecContextPtr allocCodecContext(const AVCodec* codec) {
  CodecContextPtr c(avcodec_alloc_context3(codec));
  if (!c) throw RenderError("encoder", "out of memory allocating a codec context");
  return c;
}

constexpr std::array<int, 12> kAacRates = {8000,  11025, 12000, 16000, 22050, 24000,
                                           32000, 44100, 48000, 64000, 88200, 96000};

}  // namespace

// --- options --------------------------------------------------------------------------------

const std::vector<std::string>& x264Presets() {
  static const std::vector<std::string> presets = {"ultrafast", "superfast", "veryfast", "faster",
                                                   "fast",      "medium",    "slow",     "slower",
                                                   "veryslow",  "placebo"};
  return presets;
}

void validate(const EncodeOptions& o) {
  // Subject "encode option <field>"; the message gives the value and the rule.
  auto fail = [](const std::string& field, const std::string& value, const std::string& rule) {
    throw RenderError("encode option " + field, "invalid value " + value + ": " + rule);
  };
  const auto range = [](int lo, int hi) { return std::to_string(lo) + ".." + std::to_string(hi); };
  auto size_ok = [](int v) { return v >= kMinVideoSize && v <= kMaxImageSize && v % 2 == 0; };
  const std::string size_rule = "must be an even number in " + range(kMinVideoSize, kMaxImageSize);
  if (!size_ok(o.width)) fail("width", std::to_string(o.width), size_rule);
  if (!size_ok(o.height)) fail("height", std::to_string(o.height), size_rule);
  if (o.fps < kMinVideoFps || o.fps > kMaxVideoFps)
    fail("fps", std::to_string(o.fps), "must be in " + range(kMinVideoFps, kMaxVideoFps));
  if (o.crf < kMinCrf || o.crf > kMaxCrf)
    fail("crf", std::to_string(o.crf), "must be in " + range(kMinCrf, kMaxCrf));
  const auto& presets = x264Presets();
  if (std::find(presets.begin(), presets.end(), o.preset) == presets.end()) {
    std::string names;
    for (const auto& p : presets) names += (names.empty() ? "" : ", ") + p;
    fail("preset", "'" + o.preset + "'", "must be one of the x264 presets " + names);
  }
  if (std::find(kAacRates.begin(), kAacRates.end(), o.audio_rate) == kAacRates.end()) {
    fail("audio_rate", std::to_string(o.audio_rate),
         "must be an AAC sample rate (8000, 11025, ..., 48000, ..., 96000 Hz)");
  }
}

void loadEncoderLibraries() { libav_api::load(); }

// --- Mp4Writer ------------------------------------------------------------------------------

namespace {

// The video stream: x264 context, the yuv420p frame it reads (filled by rgbaToYuv420) and the
// packet it writes into.
struct VideoOutput {
  AVStream* stream = nullptr;  // owned by the format context
  CodecContextPtr codec;
  FramePtr frame;
  PacketPtr packet;
  std::int64_t next_pts = 0;  // in 1/fps
};

// The audio stream: AAC context, the fltp frame of frame_size samples, the packet. The
// resampler is made per writeAudio() call (it knows the input rate only then).
struct AudioOutput {
  AVStream* stream = nullptr;
  CodecContextPtr codec;
  FramePtr frame;
  PacketPtr packet;
  std::deque<PacketPtr> pending;  // encoded, not yet muxed; timestamps in the stream time base
  bool written = false;           // writeAudio() was called
};

}  // namespace

struct Mp4Writer::Impl {
  // Declaration order matters: the codecs are freed first, then the muxer's file is closed
  // (format context), then the temporary (file) is closed and, when not committed, discarded.
  std::string path;
  EncodeOptions options;
  std::unique_ptr<base::AtomicFile> file;
  FormatContextPtr format;
  VideoOutput video;
  AudioOutput audio;
  bool with_audio = false;
  bool finished = false;

  Impl(const std::string& p, const EncodeOptions& o, bool a) : path(p), options(o), with_audio(a) {}

  std::string where() const { return "encoding '" + path + "'"; }

  void openVideo();
  void openAudio();
  void encodeVideo(const AVFrame* frame);  // nullptr flushes
  void sendAudio(const AVFrame* frame);    // nullptr flushes
  // Muxes the pending audio packets that start no later than `ts` (in `tb`); all if !bounded.
  void muxAudioUpTo(std::int64_t ts, AVRational tb, bool bounded = true);
  void muxAllAudio() { muxAudioUpTo(0, AVRational{1, 1}, false); }
};

void Mp4Writer::Impl::openVideo() {
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) {
    throw RenderError(kVideoCodec, where() + ": the libx264 encoder is not available");
  }
  video.stream = avformat_new_stream(format.get(), nullptr);
  if (video.stream == nullptr) throw RenderError(kMuxer, where() + ": cannot add the video stream");
  video.codec = allocCodecContext(codec);
  AVCodecContext* c = video.codec.get();
  c->width = options.width;
  c->height = options.height;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, options.fps};  // frame k has pts k: exact constant frame rate
  c->framerate = AVRational{options.fps, 1};
  c->sample_aspect_ratio = AVRational{1, 1};
  // BT.601 limited range, chroma at the 2x2 block centres: what rgbaToYuv420 produces; tagged
  // so that players do not guess.
  c->color_range = AVCOL_RANGE_MPEG;
  c->colorspace = AVCOL_SPC_SMPTE170M;
  c->color_primaries = AVCOL_PRI_SMPTE170M;
  c->color_trc = AVCOL_TRC_SMPTE170M;
  c->chroma_sample_location = AVCHROMA_LOC_CENTER;
  // x264's output depends on its number of frame threads, and its automatic count (1.5 x the
  // CPUs the process may run on) on the machine and the CPU affinity: a shard built on a node of
  // another size, or bound to fewer CPUs, would not be byte for byte the same clip. The count is
  // fixed at kX264Threads, the automatic count of the 2-core machine the figures are measured
  // on, so the bytes are the inputs' alone (docs/design.md "Rendering and GL backends").
  c->thread_count = kX264Threads;
  check(av_opt_set(c->priv_data, "preset", options.preset.c_str(), 0), kVideoCodec,
        where() + ": x264 preset");
  check(av_opt_set(c->priv_data, "crf", std::to_string(options.crf).c_str(), 0), kVideoCodec,
        where() + ": x264 crf");
  if ((format->oformat->flags & AVFMT_GLOBALHEADER) != 0) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  check(avcodec_open2(c, codec, nullptr), kVideoCodec, where() + ": opening libx264");
  check(avcodec_parameters_from_context(video.stream->codecpar, c), kVideoCodec,
        where() + ": video parameters");
  video.stream->time_base = c->time_base;  // a hint; the muxer may choose a finer one
  video.stream->avg_frame_rate = c->framerate;
  video.stream->r_frame_rate = c->framerate;

  video.frame = allocFrame();
  video.frame->format = c->pix_fmt;
  video.frame->width = c->width;
  video.frame->height = c->height;
  check(av_frame_get_buffer(video.frame.get(), 0), kVideoCodec,
        where() + ": allocating the video frame");
  video.packet = allocPacket();
}

void Mp4Writer::Impl::openAudio() {
  const AVCodec* codec = avcodec_find_encoder_by_name("aac");
  if (codec == nullptr)
    throw RenderError(kAudioCodec, where() + ": the AAC encoder is not available");
  audio.stream = avformat_new_stream(format.get(), nullptr);
  if (audio.stream == nullptr) throw RenderError(kMuxer, where() + ": cannot add the audio stream");
  audio.codec = allocCodecContext(codec);
  AVCodecContext* c = audio.codec.get();
  c->sample_fmt = AV_SAMPLE_FMT_FLTP;
  c->sample_rate = options.audio_rate;
  const AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  check(av_channel_layout_copy(&c->ch_layout, &mono), kAudioCodec,
        where() + ": audio channel layout");
  c->bit_rate = 96000;  // mono speech
  c->time_base = AVRational{1, options.audio_rate};
  if ((format->oformat->flags & AVFMT_GLOBALHEADER) != 0) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  // The "fast" coder (not the default two-loop search) encodes the speech in a third of the
  // time, 10 s in ~40 ms instead of ~140 ms on the 2-core machine: a fixed cost of every clip.
  check(av_opt_set(c->priv_data, "aac_coder", "fast", 0), kAudioCodec, where() + ": AAC coder");
  check(avcodec_open2(c, codec, nullptr), kAudioCodec, where() + ": opening the AAC encoder");
  check(avcodec_parameters_from_context(audio.stream->codecpar, c), kAudioCodec,
        where() + ": audio parameters");
  audio.stream->time_base = c->time_base;

  audio.frame = allocFrame();
  audio.frame->format = c->sample_fmt;
  audio.frame->sample_rate = c->sample_rate;
  audio.frame->nb_samples = c->frame_size > 0 ? c->frame_size : 1024;
  check(av_channel_layout_copy(&audio.frame->ch_layout, &c->ch_layout), kAudioCodec,
        where() + ": audio layout");
  check(av_frame_get_buffer(audio.frame.get(), 0), kAudioCodec,
        where() + ": allocating the audio frame");
  audio.packet = allocPacket();
}

Mp4Writer::Mp4Writer(const std::string& path, const EncodeOptions& options, bool with_audio) {
  // libav's default log level prints x264's statistics for every file; our errors come back as
  // RenderError, so only libav's own errors are left on stderr.
  validate(options);
  libav_api::load();
  static std::once_flag quiet;
  std::call_once(quiet, [] {
    if (av_log_get_level() > AV_LOG_ERROR) av_log_set_level(AV_LOG_ERROR);
  });
  impl_ = std::make_unique<Impl>(path, options, with_audio);
  Impl& m = *impl_;
  m.file = renderFileIo([&] { return std::make_unique<base::AtomicFile>(path); });

  AVFormatContext* raw = nullptr;
  // The format is named: the temporary's name ("/proc/self/fd/N", ".NAME.tmp-XXXXXX") says
  // nothing.
  check(avformat_alloc_output_context2(&raw, nullptr, "mp4", m.file->openPath().c_str()), kMuxer,
        m.where() + ": creating the MP4 muxer");
  m.format.reset(raw);

  m.openVideo();
  if (with_audio) m.openAudio();

  // libavformat opens the temporary by name (and re-opens it for reading in the faststart pass).
  check(avio_open(&m.format->pb, m.file->openPath().c_str(), AVIO_FLAG_WRITE), path,
        "cannot open the temporary file " + m.file->openPath() + " for writing");

  AVDictionary* mux_options = nullptr;
  // faststart: after the media data is written, the trailer rewrites the file with the 'moov'
  // index before 'mdat', so that a browser can start playing before the download ends.
  av_dict_set(&mux_options, "movflags", "+faststart", 0);
  const int ret = avformat_write_header(m.format.get(), &mux_options);
  av_dict_free(&mux_options);
  check(ret, kMuxer, m.where() + ": writing the MP4 header");
}

Mp4Writer::~Mp4Writer() = default;  // an unfinished file is closed, then discarded (Impl order)

std::int64_t Mp4Writer::framesWritten() const { return impl_->video.next_pts; }

void Mp4Writer::Impl::muxAudioUpTo(std::int64_t ts, AVRational tb, bool bounded) {
  while (!audio.pending.empty()) {
    AVPacket* p = audio.pending.front().get();
    if (bounded && av_compare_ts(p->dts, audio.stream->time_base, ts, tb) > 0) break;
    check(av_interleaved_write_frame(format.get(), p), kMuxer, where() + ": writing audio");
    audio.pending.pop_front();
  }
}

void Mp4Writer::Impl::encodeVideo(const AVFrame* frame) {
  AVCodecContext* c = video.codec.get();
  check(avcodec_send_frame(c, frame), kVideoCodec, where() + ": sending a frame to libx264");
  for (;;) {
    const int ret = avcodec_receive_packet(c, video.packet.get());
    if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) break;
    check(ret, kVideoCodec, where() + ": encoding video");
    AVPacket* p = video.packet.get();
    if (p->duration == 0) p->duration = 1;  // one frame, in 1/fps (gives the last frame its length)
    av_packet_rescale_ts(p, c->time_base, video.stream->time_base);
    p->stream_index = video.stream->index;
    // Audio packets that start no later than this video packet go first, so the muxer gets
    // both streams in time order and never has to hold more than a packet or two.
    if (with_audio) muxAudioUpTo(p->dts, video.stream->time_base);
    check(av_interleaved_write_frame(format.get(), p), kMuxer, where() + ": writing video");
  }
}

void Mp4Writer::writeVideoFrame(const Image& rgba) {
  Impl& m = *impl_;
  if (m.finished) throw RenderError(m.where() + ": writeVideoFrame() after finish()");
  if (m.with_audio && !m.audio.written) {
    throw RenderError(m.where() + ": writeAudio() must come before the first video frame");
  }
  if (rgba.width != m.options.width || rgba.height != m.options.height ||
      rgba.rgba.size() != static_cast<std::size_t>(rgba.width) * rgba.height * 4) {
    throw RenderError(m.where() + ": frame " + std::to_string(m.video.next_pts) + " is " +
                      std::to_string(rgba.width) + "x" + std::to_string(rgba.height) +
                      ", expected " + std::to_string(m.options.width) + "x" +
                      std::to_string(m.options.height) + " RGBA");
  }
  AVFrame* f = m.video.frame.get();
  // The encoder may still reference the previous frame's buffers.
  check(av_frame_make_writable(f), kVideoCodec, m.where() + ": making the video frame writable");
  rgbaToYuv420(
      rgba, {f->data[0], f->linesize[0], f->data[1], f->linesize[1], f->data[2], f->linesize[2]});
  f->pts = m.video.next_pts++;
  m.encodeVideo(f);
}

void Mp4Writer::Impl::sendAudio(const AVFrame* frame) {
  AVCodecContext* c = audio.codec.get();
  check(avcodec_send_frame(c, frame), kAudioCodec,
        where() + ": sending samples to the AAC encoder");
  for (;;) {
    const int ret = avcodec_receive_packet(c, audio.packet.get());
    if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) break;
    check(ret, kAudioCodec, where() + ": encoding audio");
    PacketPtr p = allocPacket();
    av_packet_move_ref(p.get(), audio.packet.get());
    av_packet_rescale_ts(p.get(), c->time_base, audio.stream->time_base);
    p->stream_index = audio.stream->index;
    audio.pending.push_back(std::move(p));
  }
}

void Mp4Writer::writeAudio(const std::vector<std::int16_t>& mono, int sample_rate) {
  Impl& m = *impl_;
  if (!m.with_audio) throw RenderError(m.where() + ": writeAudio() on a writer without audio");
  if (m.audio.written) throw RenderError(m.where() + ": writeAudio() called twice");
  if (m.video.next_pts > 0) {
    throw RenderError(m.where() + ": writeAudio() must come before the first video frame");
  }
  if (sample_rate < 1000 || sample_rate > 384000) {
    throw RenderError(m.where() + ": speech sample rate " + std::to_string(sample_rate) +
                      " Hz is out of range (1000..384000)");
  }
  if (mono.empty()) throw RenderError(m.where() + ": the speech waveform is empty");
  AVCodecContext* c = m.audio.codec.get();

  // Resample the whole waveform (10 s of speech is 160 000 samples in, 480 000 out).
  SwrContext* raw = nullptr;
  AVChannelLayout layout = AV_CHANNEL_LAYOUT_MONO;  // (swr takes non-const pointers)
  check(swr_alloc_set_opts2(&raw, &layout, AV_SAMPLE_FMT_FLTP, c->sample_rate, &layout,
                            AV_SAMPLE_FMT_S16, sample_rate, 0, nullptr),
        kResampler, m.where() + ": creating the resampler");
  SwrPtr swr(raw);
  check(swr_init(swr.get()), kResampler, m.where() + ": initialising the resampler");
  const auto in_count = static_cast<int>(mono.size());
  // The output has exactly the input's duration: n_out = round(n_in * out_rate / in_rate).
  const std::int64_t expected =
      av_rescale_rnd(in_count, c->sample_rate, sample_rate, AV_ROUND_NEAR_INF);
  std::vector<float> out(static_cast<std::size_t>(expected) + kResampleSlack);
  // In blocks of kResampleBlock input samples, each call offered only the room its block can
  // fill (swr_get_out_samples): swresample sizes its internal buffers by the input and by the
  // output room it is given, and the whole waveform, or the whole output buffer as room, made it
  // allocate (and fault in) megabytes. The samples come out the same either way.
  int got = 0;
  const auto room = [&](int n) {
    return std::min(swr_get_out_samples(swr.get(), n), static_cast<int>(out.size()) - got);
  };
  for (int offset = 0; offset < in_count; offset += kResampleBlock) {
    const int n = std::min(kResampleBlock, in_count - offset);
    std::uint8_t* out_planes[1] = {reinterpret_cast<std::uint8_t*>(out.data() + got)};
    const std::uint8_t* in_planes[1] = {
        reinterpret_cast<const std::uint8_t*>(mono.data() + offset)};
    got += check(swr_convert(swr.get(), out_planes, room(n), in_planes, n), kResampler,
                 m.where() + ": resampling");
  }
  // Drain the filter's delay (swresample's output is aligned with its input: sample 0 out is
  // at t = 0).
  std::uint8_t* out_planes[1] = {reinterpret_cast<std::uint8_t*>(out.data() + got)};
  got += check(swr_convert(swr.get(), out_planes, room(0), nullptr, 0), kResampler,
               m.where() + ": resampling");
  out.resize(static_cast<std::size_t>(std::min<std::int64_t>(got, expected)));

  AVFrame* f = m.audio.frame.get();
  const int frame_size = f->nb_samples;
  const bool small_last = (c->codec->capabilities & AV_CODEC_CAP_SMALL_LAST_FRAME) != 0;
  for (std::size_t offset = 0; offset < out.size();
       offset += static_cast<std::size_t>(frame_size)) {
    check(av_frame_make_writable(f), kAudioCodec, m.where() + ": making the audio frame writable");
    const auto n = static_cast<int>(std::min<std::size_t>(frame_size, out.size() - offset));
    auto* dst = reinterpret_cast<float*>(f->data[0]);
    std::copy_n(out.data() + offset, n, dst);
    std::fill(dst + n, dst + frame_size, 0.0f);
    f->nb_samples = (n < frame_size && small_last) ? n : frame_size;
    f->pts = static_cast<std::int64_t>(offset);  // in 1/audio_rate, from 0
    m.sendAudio(f);
  }
  f->nb_samples = frame_size;
  m.sendAudio(nullptr);  // flush: the encoder's delayed packets
  m.audio.written = true;
}

void Mp4Writer::finish() {
  Impl& m = *impl_;
  if (m.finished) throw RenderError(m.where() + ": finish() called twice");
  if (m.with_audio && !m.audio.written) throw RenderError(m.where() + ": no audio was written");
  if (m.video.next_pts == 0) throw RenderError(m.where() + ": no video frame was written");
  m.encodeVideo(nullptr);  // flush x264's lookahead and B-frames
  if (m.with_audio) m.muxAllAudio();
  check(av_write_trailer(m.format.get()), kMuxer, m.where() + ": writing the MP4 index");
  check(avio_closep(&m.format->pb), m.path, "closing the temporary file");
  renderFileIo([&] { m.file->commit(); });
  m.finished = true;
}

// --- RawWriter ------------------------------------------------------------------------------

struct RawWriter::Impl {
  std::string path;
  int width = 0, height = 0;
  base::AtomicFile file;  // written frame by frame (no stdio buffering: a frame is one write)
  bool finished = false;
  Impl(const std::string& p, int w, int h) : path(p), width(w), height(h), file(p) {}
};

RawWriter::RawWriter(const std::string& path, int width, int height) {
  if (width <= 0 || height <= 0) throw RenderError("raw frames: invalid size");
  impl_ = renderFileIo([&] { return std::make_unique<Impl>(path, width, height); });
}

RawWriter::~RawWriter() = default;

void RawWriter::writeVideoFrame(const Image& rgba) {
  Impl& m = *impl_;
  if (m.finished) throw RenderError("raw frames '" + m.path + "': write after finish()");
  const std::size_t bytes = static_cast<std::size_t>(m.width) * m.height * 4;
  if (rgba.width != m.width || rgba.height != m.height || rgba.rgba.size() != bytes) {
    throw RenderError("raw frames '" + m.path + "': frame size differs from " +
                      std::to_string(m.width) + "x" + std::to_string(m.height));
  }
  renderFileIo([&] {
    m.file.write(std::string_view(reinterpret_cast<const char*>(rgba.rgba.data()), bytes));
  });
}

void RawWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw RenderError("raw frames '" + m.path + "': finish() called twice");
  renderFileIo([&] { m.file.commit(); });
  m.finished = true;
}

}  // namespace gesturelab::render
