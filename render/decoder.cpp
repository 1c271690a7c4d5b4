// MP4 -> RGBA frames with libavformat/libavcodec (FFmpeg's decode_video.c pattern: read packets,
// send them to the decoder, receive frames; flush at the end).
#include "render/decoder.h"

#include <algorithm>

#include "render/error.h"
#include "render/libav_api.h"

namespace gesturelab::render {

namespace {

struct FormatCloser {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct CodecFreer {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct PacketFreer {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FrameFreer {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};

std::string avError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

std::uint8_t clamp8(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

}  // namespace

struct Mp4FrameReader::Impl {
  std::string path;
  std::unique_ptr<AVFormatContext, FormatCloser> fmt;
  std::unique_ptr<AVCodecContext, CodecFreer> codec;
  std::unique_ptr<AVPacket, PacketFreer> packet{av_packet_alloc()};
  std::unique_ptr<AVFrame, FrameFreer> frame{av_frame_alloc()};
  int stream = -1;
  bool flushed = false, finished = false;

  // A decoded frame into `out`; false at the end.
  bool receive(Image& out) {
    for (;;) {
      const int r = avcodec_receive_frame(codec.get(), frame.get());
      if (r == 0) {
        if (frame->format != AV_PIX_FMT_YUV420P)
          throw RenderError(path, "decoded frames are not yuv420p");
        yuv420ToRgba(frame->data[0], frame->linesize[0], frame->data[1], frame->linesize[1],
                     frame->data[2], frame->linesize[2], frame->width, frame->height, out);
        av_frame_unref(frame.get());
        return true;
      }
      if (r == AVERROR_EOF) {
        finished = true;
        return false;
      }
      if (r != AVERROR(EAGAIN)) throw RenderError(path, "cannot decode: " + avError(r));
      if (flushed) {
        finished = true;
        return false;
      }
      // Feed the next packet of the video stream (or flush at the end of the file).
      for (;;) {
        const int rd = av_read_frame(fmt.get(), packet.get());
        if (rd == AVERROR_EOF) {
          avcodec_send_packet(codec.get(), nullptr);
          flushed = true;
          break;
        }
        if (rd < 0) throw RenderError(path, "cannot read: " + avError(rd));
        if (packet->stream_index != stream) {
          av_packet_unref(packet.get());
          continue;
        }
        const int s = avcodec_send_packet(codec.get(), packet.get());
        av_packet_unref(packet.get());
        if (s < 0) throw RenderError(path, "cannot decode: " + avError(s));
        break;
      }
    }
  }
};

Mp4FrameReader::Mp4FrameReader(const std::string& path)
    : impl_((libav_api::load(), std::make_unique<Impl>())) {
  impl_->path = path;
  AVFormatContext* f = nullptr;
  if (const int r = avformat_open_input(&f, path.c_str(), nullptr, nullptr); r < 0)
    throw RenderError(path, "cannot open: " + avError(r));
  impl_->fmt.reset(f);
  if (const int r = avformat_find_stream_info(f, nullptr); r < 0)
    throw RenderError(path, "cannot read the streams: " + avError(r));
  const AVCodec* dec = nullptr;
  impl_->stream = av_find_best_stream(f, AVMEDIA_TYPE_VIDEO, -1, -1, &dec, 0);
  if (impl_->stream < 0 || dec == nullptr) throw RenderError(path, "has no video stream");
  impl_->codec.reset(avcodec_alloc_context3(dec));
  if (!impl_->codec || !impl_->packet || !impl_->frame)
    throw RenderError(path, "out of memory opening the decoder");
  avcodec_parameters_to_context(impl_->codec.get(), f->streams[impl_->stream]->codecpar);
  impl_->codec->thread_count = 1;  // the stimulus builder runs decoders side by side
  if (const int r = avcodec_open2(impl_->codec.get(), dec, nullptr); r < 0)
    throw RenderError(path, "cannot open the decoder: " + avError(r));
}

Mp4FrameReader::~Mp4FrameReader() = default;

bool Mp4FrameReader::next(Image& out) {
  if (impl_->finished) return false;
  return impl_->receive(out);
}

int Mp4FrameReader::width() const { return impl_->codec->width; }
int Mp4FrameReader::height() const { return impl_->codec->height; }

void yuv420ToRgba(const std::uint8_t* y, int y_stride, const std::uint8_t* cb, int cb_stride,
                  const std::uint8_t* cr, int cr_stride, int width, int height, Image& out) {
  out.width = width;
  out.height = height;
  out.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  // Fixed point, 16 fractional bits: 1.164 = 76309 / 65536 etc.
  constexpr int kY = 76309, kRCr = 104597, kGCr = 53279, kGCb = 25675, kBCb = 132201;
  constexpr int kHalf = 1 << 15;
  for (int j = 0; j < height; ++j) {
    const std::uint8_t* yr = y + static_cast<std::ptrdiff_t>(j) * y_stride;
    const std::uint8_t* cbr = cb + static_cast<std::ptrdiff_t>(j / 2) * cb_stride;
    const std::uint8_t* crr = cr + static_cast<std::ptrdiff_t>(j / 2) * cr_stride;
    std::uint8_t* o = out.rgba.data() + static_cast<std::size_t>(j) * width * 4;
    for (int i = 0; i < width; ++i) {
      const int yy = kY * (yr[i] - 16);
      const int u = cbr[i / 2] - 128, v = crr[i / 2] - 128;
      o[0] = clamp8((yy + kRCr * v + kHalf) >> 16);
      o[1] = clamp8((yy - kGCr * v - kGCb * u + kHalf) >> 16);
      o[2] = clamp8((yy + kBCb * u + kHalf) >> 16);
      o[3] = 255;
      o += 4;
    }
  }
}

namespace {

class DecodedFrameRenderer : public FrameRenderer {
 public:
  DecodedFrameRenderer(const std::string& path, int width, int height)
      : path_(path), reader_(path), width_(width), height_(height) {
    if (reader_.width() != width || reader_.height() != height) {
      throw RenderError(path, "is " + std::to_string(reader_.width()) + "x" +
                                  std::to_string(reader_.height()) + ", expected " +
                                  std::to_string(width) + "x" + std::to_string(height));
    }
  }
  void render(std::size_t k, Image& out) override {
    if (have_ && k < index_) {
      throw RenderError(path_, "frame " + std::to_string(k) + " asked for after frame " +
                                   std::to_string(index_) + " (decoding goes forwards only)");
    }
    while (!have_ || index_ < k) {
      if (!reader_.next(current_)) {
        throw RenderError(path_, "has no frame " + std::to_string(k) + " (it ends after " +
                                     std::to_string(have_ ? index_ + 1 : 0) + " frames)");
      }
      index_ = have_ ? index_ + 1 : 0;
      have_ = true;
    }
    out.width = width_;
    out.height = height_;
    out.rgba = current_.rgba;
  }

 private:
  std::string path_;
  Mp4FrameReader reader_;
  int width_, height_;
  Image current_;
  std::size_t index_ = 0;
  bool have_ = false;
};

}  // namespace

std::unique_ptr<FrameRenderer> makeDecodedFrameRenderer(const std::string& path, int width,
                                                        int height) {
  return std::make_unique<DecodedFrameRenderer>(path, width, height);
}

}  // namespace gesturelab::render
