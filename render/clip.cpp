// Clips and the render -> encode pipeline: a render thread fills frames, the calling thread
// encodes them; they meet in a bounded queue whose buffers are recycled, so memory stays at
// frameQueueCapacity() frames however long the clip is.
#include "render/clip.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <future>
#include <mutex>
#include <numbers>
#include <optional>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>

namespace gesturelab::render {
namespace {

namespace fs = std::filesystem;

// Frames in flight between the render thread and the encoder (frameQueueCapacity): about
// kFrameQueueBytes of them, at least kMinFrameQueue and at most kMaxFrameQueue frames.
constexpr double kFrameQueueBytes = 32.0 * 1024 * 1024;
constexpr double kMinFrameQueue = 8, kMaxFrameQueue = 24;

// How much the encoder's thread lowers its priority (nice value; see streamFrames).
constexpr int kEncoderNiceIncrement = 10;

// Full scale of a 16-bit PCM sample: samples / kInt16FullScale lie in [-1, 1).
constexpr double kInt16FullScale = 32768.0;

// A bounded queue of frames between one producer (the render thread) and one consumer (the
// encoder). At most `capacity` Image buffers ever exist; the consumer gives each back after use
// and the producer refills it.
class FrameQueue {
 public:
  explicit FrameQueue(std::size_t capacity) : capacity_(capacity) {}

  // Producer: an empty-or-stale buffer to fill; waits while all buffers are in flight.
  // nullopt once cancelled.
  std::optional<Image> acquire() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return cancelled_ || !free_.empty() || created_ < capacity_; });
    if (cancelled_) return std::nullopt;
    if (!free_.empty()) {
      Image img = std::move(free_.front());
      free_.pop_front();
      return img;
    }
    ++created_;
    return Image{};
  }

  // Producer: hands over a filled frame. False once cancelled.
  bool push(Image&& img) {
    std::lock_guard lock(mutex_);
    if (cancelled_) return false;
    ready_.push_back(std::move(img));
    changed_.notify_all();
    return true;
  }

  // Producer: no more frames will come.
  void close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    changed_.notify_all();
  }

  // Consumer: the next frame; nullopt after the last one or once cancelled.
  std::optional<Image> pop() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return cancelled_ || !ready_.empty() || closed_; });
    if (cancelled_ || ready_.empty()) return std::nullopt;
    Image img = std::move(ready_.front());
    ready_.pop_front();
    return img;
  }

  // Consumer: gives a buffer back for reuse.
  void release(Image&& img) {
    std::lock_guard lock(mutex_);
    free_.push_back(std::move(img));
    changed_.notify_all();
  }

  // Either side: stop everything (an error, or the consumer is done).
  void cancel() {
    std::lock_guard lock(mutex_);
    cancelled_ = true;
    changed_.notify_all();
  }

 private:
  const std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Image> ready_, free_;
  std::size_t created_ = 0;
  bool closed_ = false, cancelled_ = false;
};

// Cancels the queue and joins the render thread on every way out of streamFrames().
class ThreadJoiner {
 public:
  ThreadJoiner(FrameQueue& queue, std::thread& thread) : queue_(queue), thread_(thread) {}
  ~ThreadJoiner() { join(); }
  ThreadJoiner(const ThreadJoiner&) = delete;
  ThreadJoiner& operator=(const ThreadJoiner&) = delete;
  void join() {
    queue_.cancel();
    if (thread_.joinable()) thread_.join();
  }

 private:
  FrameQueue& queue_;
  std::thread& thread_;
};

// Raises the calling thread's nice value by `increment` (at most to 19), which lowers its share
// of a busy core, and the share of the threads it starts. Only speed depends on it: where the
// system refuses, the thread keeps its priority.
void lowerThisThreadPriority(int increment) {
  const auto tid = static_cast<id_t>(gettid());
  errno = 0;
  const int nice = getpriority(PRIO_PROCESS, tid);
  if (nice == -1 && errno != 0) return;
  setpriority(PRIO_PROCESS, tid, std::min(nice + increment, 19));
}

void checkParentDirectory(const std::string& path, const std::string& what) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw RenderError(path,
                      "the folder '" + parent.string() + "' for the " + what + " does not exist");
  }
}

bool sameOptions(const RenderOptions& a, const RenderOptions& b) {
  return a.width == b.width && a.height == b.height && a.samples == b.samples &&
         a.flat_colour == b.flat_colour && a.cache_static_layer == b.cache_static_layer &&
         a.gl_backend == b.gl_backend;
}

bool sameSkeleton(const synth::Skeleton& a, const synth::Skeleton& b) {
  if (a.joints.size() != b.joints.size()) return false;
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const synth::Joint &x = a.joints[j], &y = b.joints[j];
    if (x.name != y.name || x.parent != y.parent || x.offset != y.offset ||
        x.end_site != y.end_site)
      return false;
  }
  return true;
}

// The body renderer with the mouth envelope of the animation's speech.
class BodyFrameRenderer : public FrameRenderer {
 public:
  // `renderer`: one made for anim.skeleton (the caller checks) at `render`'s options, or null to
  // make it here; one made at other options is replaced.
  BodyFrameRenderer(const synth::Animation& anim, const RenderOptions& render,
                    std::unique_ptr<BodyRenderer> renderer = nullptr)
      : anim_(anim),
        renderer_(renderer && sameOptions(renderer->options(), render)
                      ? std::move(renderer)
                      : std::make_unique<BodyRenderer>(anim.skeleton, render)),
        mouth_(anim.speech) {}
  void render(std::size_t k, Image& out) override {
    const synth::AnimationFrame& f = anim_.frames.at(k);
    renderer_->render(f, mouth_.at(f.t), out);
  }

 private:
  const synth::Animation& anim_;
  std::unique_ptr<BodyRenderer> renderer_;
  MouthEnvelope mouth_;
};

// A clip: the member renderer draws straight into the output frame.
class ClipProducer : public FrameProducer {
 public:
  explicit ClipProducer(std::unique_ptr<FrameRenderer> renderer) : renderer_(std::move(renderer)) {}
  void produce(std::size_t k, Image& out) override { renderer_->render(k, out); }

 private:
  std::unique_ptr<FrameRenderer> renderer_;
};

bool isVowelPhone(std::string_view p) {
  static constexpr std::string_view kVowels[] = {"aa", "ae", "ah", "ao", "aw", "ax", "ay", "eh",
                                                 "er", "ey", "ih", "iy", "ow", "oy", "uh", "uw"};
  return std::find(std::begin(kVowels), std::end(kVowels), p) != std::end(kVowels);
}

}  // namespace

// --- mouth ----------------------------------------------------------------------------------

MouthEnvelope::MouthEnvelope(const synth::SpeechTiming& speech) : speech_(&speech) {
  if (speech.samples.empty() || speech.sample_rate <= 0) return;
  const double rate = speech.sample_rate;
  const auto n = speech.samples.size();
  // Prefix sums of squares (samples scaled to [-1, 1)): each window's RMS in O(1).
  std::vector<double> sq(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = speech.samples[i] / kInt16FullScale;
    sq[i + 1] = sq[i] + s * s;
  }
  const auto half = static_cast<std::ptrdiff_t>(std::lround(kMouthWindow / 2 * rate));
  const auto hops = static_cast<std::size_t>(std::floor((n / rate) / kMouthHop)) + 1;
  env_.resize(hops);
  for (std::size_t h = 0; h < hops; ++h) {
    const auto c = static_cast<std::ptrdiff_t>(std::lround(h * kMouthHop * rate));
    const auto lo = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(c - half, 0, n));
    const auto hi = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(c + half, 0, n));
    env_[h] = hi > lo ? std::sqrt((sq[hi] - sq[lo]) / static_cast<double>(hi - lo)) : 0.0;
  }
  std::vector<double> sorted = env_;
  const auto full_index =
      static_cast<std::size_t>(std::floor(kMouthPercentile * (sorted.size() - 1)));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(full_index),
                   sorted.end());
  const double full = sorted[full_index];
  for (double& e : env_) e = full > 0 ? std::min(1.0, e / full) : 0.0;
}

double MouthEnvelope::at(double t) const {
  if (!env_.empty()) {
    const double x = t / kMouthHop;
    if (!(x >= 0) || x > static_cast<double>(env_.size() - 1)) return 0.0;
    const auto i = static_cast<std::size_t>(x);
    if (i + 1 >= env_.size()) return env_.back();
    const double u = x - static_cast<double>(i);
    return env_[i] * (1 - u) + env_[i + 1] * u;
  }
  // No waveform: from the phones.
  for (const synth::Phone& p : speech_->phones) {
    if (t < p.start || t >= p.end) continue;
    if (p.name == "pau" || p.word < 0) return 0.0;
    if (!isVowelPhone(p.name)) return kMouthPhoneBase;
    const double u = (t - p.start) / std::max(1e-6, p.end - p.start);
    return kMouthPhoneBase + kMouthVowelSwing * std::sin(std::numbers::pi * u);
  }
  return 0.0;
}

double mouthOpenAt(const synth::SpeechTiming& speech, double t) {
  return MouthEnvelope(speech).at(t);
}

// --- validation -----------------------------------------------------------------------------

void validateAnimation(const synth::Animation& anim, int fps, const std::string& what) {
  const std::string source = anim.utterance.empty() ? "" : " (" + anim.utterance + ")";
  const std::string subject = what + source;
  if (anim.speech.words.empty()) throw RenderError(subject, "the utterance has no words");
  if (anim.frames.empty()) throw RenderError(subject, "the animation has no frames");
  if (anim.fps != fps) {
    throw RenderError(subject, "the animation is at " + std::to_string(anim.fps) +
                                   " fps but the video is at " + std::to_string(fps) + " fps");
  }
  const auto expected = static_cast<std::size_t>(std::ceil(anim.duration * fps - 1e-9));
  if (anim.frames.size() != expected) {
    throw RenderError(subject,
                      std::to_string(anim.frames.size()) +
                          " frames, expected ceil(duration x fps) = " + std::to_string(expected));
  }
  if (!anim.speech.samples.empty() && anim.speech.sample_rate <= 0) {
    throw RenderError(subject,
                      "invalid speech sample rate " + std::to_string(anim.speech.sample_rate));
  }
}

std::size_t stillFrameIndex(const synth::Animation& anim) {
  const std::size_t n = anim.frames.size();
  if (n == 0) return 0;
  std::optional<double> first;
  for (const synth::AnimatedGesture& g : anim.gestures) {
    if (g.stroke_ends.empty()) continue;
    if (!first || g.stroke_ends.front() < *first) first = g.stroke_ends.front();
  }
  if (!first) return n / 2;
  return frameIndexAt(anim, *first);
}

std::size_t frameIndexAt(const synth::Animation& anim, double t) {
  const std::size_t n = anim.frames.size();
  if (n == 0) return 0;
  const auto k = std::llround(t * anim.fps);
  return static_cast<std::size_t>(std::clamp<long long>(k, 0, static_cast<long long>(n) - 1));
}

std::unique_ptr<FrameRenderer> makeBodyFrameRenderer(const synth::Animation& animation,
                                                     const RenderOptions& render) {
  return std::make_unique<BodyFrameRenderer>(animation, render);
}

// --- pipeline -------------------------------------------------------------------------------

std::size_t frameQueueCapacity(int width, int height) {
  const double frame_bytes = 4.0 * std::max(width, 1) * std::max(height, 1);
  return static_cast<std::size_t>(
      std::clamp(kFrameQueueBytes / frame_bytes, kMinFrameQueue, kMaxFrameQueue));
}

void streamFrames(const StreamSpec& spec, const ClipOptions& options,
                  const std::function<std::unique_ptr<FrameProducer>()>& make_producer,
                  const std::string& out_path) {
  EncodeOptions encode = options.encode;
  encode.width = spec.width;
  encode.height = spec.height;
  validate(encode);
  const std::string& output = options.raw_path.empty() ? out_path : options.raw_path;
  if (spec.frame_count == 0) throw RenderError(output, "nothing to render: no frames");
  if (!options.still_path.empty()) checkParentDirectory(options.still_path, "still");

  // The audio track covers at most the video: ceil(frames / fps x rate) samples.
  std::vector<std::int16_t> audio = spec.audio;
  if (!audio.empty()) {
    if (spec.audio_rate <= 0) {
      throw RenderError("speech", "invalid sample rate " + std::to_string(spec.audio_rate));
    }
    const auto max_samples = static_cast<std::size_t>(
        (static_cast<std::int64_t>(spec.frame_count) * spec.audio_rate + encode.fps - 1) /
        encode.fps);
    if (audio.size() > max_samples) audio.resize(max_samples);
  }

  FrameQueue queue(frameQueueCapacity(spec.width, spec.height));
  std::exception_ptr render_error;
  Image still;
  const bool want_still = !options.still_path.empty();
  std::thread render_thread([&] {
    try {
      std::unique_ptr<FrameProducer> producer = make_producer();  // made on this thread
      for (std::size_t k = 0; k < spec.frame_count; ++k) {
        std::optional<Image> img = queue.acquire();
        if (!img) return;
        producer->produce(k, *img);
        if (img->width != spec.width || img->height != spec.height ||
            img->rgba.size() != static_cast<std::size_t>(spec.width) * spec.height * 4) {
          throw RenderError("frame renderer", "frame " + std::to_string(k) + " was rendered at " +
                                                  std::to_string(img->width) + "x" +
                                                  std::to_string(img->height) + ", expected " +
                                                  std::to_string(spec.width) + "x" +
                                                  std::to_string(spec.height));
        }
        if (want_still && k == spec.still_frame) still = *img;
        if (!queue.push(std::move(*img))) return;
      }
      queue.close();
    } catch (...) {
      render_error = std::current_exception();
      queue.cancel();
    }
  });
  ThreadJoiner joiner(queue, render_thread);

  // The encoder runs on a thread of its own, below the render thread's priority, and so do the
  // x264 threads it starts (a thread inherits its creator's nice value; on Linux that value is
  // per thread, so the caller's own priority is left alone). The render thread is the stage
  // that bounds the pipeline; at equal priority the encoder's five threads took about a fifth
  // of its core, and x264 catches up in the frame queue and its lookahead instead.
  // The output is opened (and the whole speech AAC-encoded) while the render thread sets up its
  // context and renders the first frames; a bad path still fails before any frame is encoded.
  std::unique_ptr<Mp4Writer> mp4;
  std::unique_ptr<RawWriter> raw;
  std::size_t written = 0;
  std::exception_ptr encode_error;
  std::thread encode_thread([&] {
    try {
      lowerThisThreadPriority(kEncoderNiceIncrement);
      if (!options.raw_path.empty()) {
        raw = std::make_unique<RawWriter>(options.raw_path, spec.width, spec.height);
      } else {
        mp4 = std::make_unique<Mp4Writer>(out_path, encode, !audio.empty());
        if (!audio.empty()) mp4->writeAudio(audio, spec.audio_rate);
      }
      while (std::optional<Image> img = queue.pop()) {
        if (mp4) {
          mp4->writeVideoFrame(*img);
        } else {
          raw->writeVideoFrame(*img);
        }
        ++written;
        queue.release(std::move(*img));
      }
    } catch (...) {
      encode_error = std::current_exception();
      queue.cancel();
    }
  });
  encode_thread.join();  // its body catches everything: nothing above can skip this
  joiner.join();
  if (encode_error) std::rethrow_exception(encode_error);
  if (render_error) std::rethrow_exception(render_error);
  if (written != spec.frame_count) {
    throw RenderError(output, "rendered " + std::to_string(written) + " of " +
                                  std::to_string(spec.frame_count) + " frames");
  }
  if (want_still && still.rgba.empty()) {
    throw RenderError(options.still_path, "the still frame was not rendered");
  }

  // The still first: if it cannot be written, the clip is not committed either, and a clip
  // already at its path keeps its bytes (removing a committed clip would lose the old one).
  if (want_still) writePng(still, options.still_path);
  if (mp4) {
    mp4->finish();
  } else {
    raw->finish();
  }
}

// --- clips ----------------------------------------------------------------------------------

void renderClip(const synth::Animation& anim, const ClipOptions& options,
                const std::string& out_path) {
  validate(options.encode);
  validateAnimation(anim, options.encode.fps, "clip");
  StreamSpec spec;
  spec.width = options.encode.width;
  spec.height = options.encode.height;
  spec.frame_count = anim.frames.size();
  spec.audio = anim.speech.samples;
  spec.audio_rate = anim.speech.sample_rate;
  spec.still_frame = stillFrameIndex(anim);
  RenderOptions render = options.render;
  render.width = spec.width;
  render.height = spec.height;
  const FrameRendererFactory factory =
      options.frame_renderer ? options.frame_renderer : FrameRendererFactory(makeBodyFrameRenderer);
  streamFrames(
      spec, options,
      [&]() -> std::unique_ptr<FrameProducer> {
        return std::make_unique<ClipProducer>(factory(anim, render));
      },
      out_path);
}

synth::Animation renderClip(const synth::Skeleton& skeleton,
                            const std::function<synth::Animation()>& make_animation,
                            const ClipOptions& options, const std::string& out_path) {
  if (options.frame_renderer) {
    synth::Animation anim = make_animation();
    renderClip(anim, options, out_path);
    return anim;
  }
  validate(options.encode);
  RenderOptions render = options.render;
  render.width = options.encode.width;
  render.height = options.encode.height;
  // The renderer is made and its first frame drawn on this helper thread, then its context is
  // released for the render thread.
  std::future<std::unique_ptr<BodyRenderer>> preparing = std::async(std::launch::async, [&] {
    auto renderer = std::make_unique<BodyRenderer>(skeleton, render);
    synth::AnimationFrame rest;  // the rest pose: identity rotations (synth/skeleton.h)
    rest.root = synth::restPose(skeleton).root;
    rest.euler.assign(skeleton.joints.size(), glm::dvec3(0.0));
    Image scratch;
    renderer->render(rest, 0.0, scratch);
    renderer->releaseContext();
    return renderer;
  });
  synth::Animation anim;
  try {
    anim = make_animation();
  } catch (...) {
    preparing.wait();  // its own error, if any, is dropped: this one came first
    throw;
  }
  // While the helper finishes (its GL set-up usually outlasts the synthesis), this thread loads
  // what the encoder needs, which the writer would otherwise load after the render started.
  if (options.raw_path.empty()) {
    try {
      loadEncoderLibraries();
    } catch (...) {
      preparing.wait();
      throw;
    }
  }
  std::unique_ptr<BodyRenderer> prepared = preparing.get();
  if (!sameSkeleton(skeleton, anim.skeleton)) prepared.reset();
  // A factory is copyable; the renderer goes to the first (only) call, on the render thread.
  auto slot = std::make_shared<std::unique_ptr<BodyRenderer>>(std::move(prepared));
  ClipOptions with_renderer = options;
  with_renderer.frame_renderer = [slot](const synth::Animation& a, const RenderOptions& r) {
    return std::unique_ptr<FrameRenderer>(
        std::make_unique<BodyFrameRenderer>(a, r, std::move(*slot)));
  };
  renderClip(anim, with_renderer, out_path);
  return anim;
}

}  // namespace gesturelab::render
