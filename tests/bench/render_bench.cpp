// Render and encode benchmarks (the targets: end-to-end >= 250 frames/s at 640x480, wall time at
// most 1.5x ffmpeg's on the same raw frames, peak memory < 300 MB). The whole-command comparison
// with ffmpeg is tests/bench/render_vs_ffmpeg.sh (./lab bench runs both); these time the stages.
// Run: ./lab bench --benchmark_filter='Render|Encode|Yuv|Setup'
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

extern "C" {
#include <libswscale/swscale.h>
}

#include "render/clip.h"
#include "render/encoder.h"
#include "render/renderer.h"
#include "render/yuv.h"
#include "synth/agent.h"
#include "synth/lexicon.h"
#include "synth/synthesize.h"
#include "tests/test_data.h"

using namespace gesturelab;

namespace {

const synth::Animation& gurleyBrown() {
  static const synth::Animation anim = [] {
    const synth::Lexicon lexicon = synth::Lexicon::load(test_data::dataDir().lexiconDir());
    const synth::AgentProfile agent = synth::loadAgentProfile(test_data::dataDir().agentFile());
    return synth::synthesizeFile(test_data::dataDir().utterance("gurley_brown"), lexicon, agent,
                                 agent.defaults, true);
  }();
  return anim;
}

double peakRssMb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

std::string scratchPath(const char* name) {
  return "/tmp/gesturelab_bench_" + std::to_string(getpid()) + "_" + name;
}

render::Image middleFrame() {
  const synth::Animation& anim = gurleyBrown();
  render::BodyRenderer renderer(anim.skeleton, render::RenderOptions{});
  render::Image img;
  renderer.render(anim.frames[anim.frames.size() / 2], 0.5, img);
  return img;
}

void setFramesPerSecond(benchmark::State& state, std::size_t frames) {
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(frames * state.iterations()), benchmark::Counter::kIsRate);
}

// BodyRenderer alone: every frame of the utterance at 640x480; args: samples, static layer
// cached (1) or every part drawn every frame (0), GL backend (0 OSMesa, 1 EGL surfaceless). Set
// LP_NUM_THREADS=0 for one thread's cost.
void BM_RenderFrames(benchmark::State& state) {
  const synth::Animation& anim = gurleyBrown();
  render::RenderOptions ro;
  ro.samples = static_cast<int>(state.range(0));
  ro.cache_static_layer = state.range(1) != 0;
  ro.gl_backend = state.range(2) != 0 ? render::GlBackend::Egl : render::GlBackend::OsMesa;
  render::BodyRenderer renderer(anim.skeleton, ro);
  const render::MouthEnvelope mouth(anim.speech);
  render::Image img;
  for (auto _ : state) {
    for (const synth::AnimationFrame& f : anim.frames) renderer.render(f, mouth.at(f.t), img);
    benchmark::DoNotOptimize(img.rgba.data());
  }
  setFramesPerSecond(state, anim.frames.size());
}
BENCHMARK(BM_RenderFrames)
    ->Args({4, 1, 0})
    ->Args({4, 1, 1})
    ->Args({4, 0, 0})
    ->Args({4, 0, 1})
    ->Args({0, 1, 0})
    ->Args({0, 1, 1})
    ->Args({0, 0, 0})
    ->Args({0, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly();

// A renderer made and its first frame drawn (context, shaders compiled at the first draw).
void BM_RendererSetup(benchmark::State& state) {
  const synth::Animation& anim = gurleyBrown();
  render::Image img;
  for (auto _ : state) {
    render::BodyRenderer renderer(anim.skeleton, render::RenderOptions{});
    renderer.render(anim.frames[0], 0.0, img);
  }
}
BENCHMARK(BM_RendererSetup)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(3)
    ->ReportAggregatesOnly();

// Mp4Writer alone on 50 pre-rendered frames, repeated to the utterance's frame count.
void BM_EncodeFrames(benchmark::State& state) {
  const synth::Animation& anim = gurleyBrown();
  std::vector<render::Image> frames;
  {
    render::BodyRenderer renderer(anim.skeleton, render::RenderOptions{});
    const render::MouthEnvelope mouth(anim.speech);
    for (std::size_t k = 0; k < anim.frames.size() && frames.size() < 50; ++k) {
      frames.emplace_back();
      renderer.render(anim.frames[k], mouth.at(anim.frames[k].t), frames.back());
    }
  }
  const std::string path = scratchPath("encode.mp4");
  for (auto _ : state) {
    render::Mp4Writer writer(path, render::EncodeOptions{}, true);
    writer.writeAudio(anim.speech.samples, anim.speech.sample_rate);
    for (std::size_t k = 0; k < anim.frames.size(); ++k)
      writer.writeVideoFrame(frames[k % frames.size()]);
    writer.finish();
  }
  std::remove(path.c_str());
  setFramesPerSecond(state, anim.frames.size());
}
BENCHMARK(BM_EncodeFrames)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly();

// The writer opened (x264 and AAC set up) and the whole speech AAC-encoded.
void BM_WriterSetup(benchmark::State& state) {
  const synth::Animation& anim = gurleyBrown();
  const std::string path = scratchPath("setup.mp4");
  for (auto _ : state) {
    render::Mp4Writer writer(path, render::EncodeOptions{}, true);
    writer.writeAudio(anim.speech.samples, anim.speech.sample_rate);
  }
}
BENCHMARK(BM_WriterSetup)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(3)
    ->ReportAggregatesOnly();

// renderClip: render thread + encoder, the synthesized animation given.
void BM_RenderClip(benchmark::State& state) {
  const synth::Animation& anim = gurleyBrown();
  const std::string path = scratchPath("clip.mp4");
  render::ClipOptions options;
  for (auto _ : state) render::renderClip(anim, options, path);
  std::remove(path.c_str());
  setFramesPerSecond(state, anim.frames.size());
  state.counters["peak_rss_MB"] = peakRssMb();
}
BENCHMARK(BM_RenderClip)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly();

// One 640x480 rendered frame to yuv420p: render/yuv.h against swscale (what it replaced).
void BM_RgbaToYuv420(benchmark::State& state) {
  const render::Image img = middleFrame();
  std::vector<std::uint8_t> y(640 * 480), u(320 * 240), v(320 * 240);
  for (auto _ : state) {
    render::rgbaToYuv420(img, {y.data(), 640, u.data(), 320, v.data(), 320});
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_RgbaToYuv420)->Unit(benchmark::kMicrosecond);

void BM_SwscaleRgbaToYuv420(benchmark::State& state) {
  const render::Image img = middleFrame();
  std::vector<std::uint8_t> y(640 * 480), u(320 * 240), v(320 * 240);
  SwsContext* sws = sws_getContext(640, 480, AV_PIX_FMT_RGBA, 640, 480, AV_PIX_FMT_YUV420P,
                                   static_cast<int>(state.range(0)), nullptr, nullptr, nullptr);
  const std::uint8_t* src[1] = {img.rgba.data()};
  const int src_stride[1] = {640 * 4};
  std::uint8_t* dst[3] = {y.data(), u.data(), v.data()};
  const int dst_stride[3] = {640, 320, 320};
  for (auto _ : state) {
    sws_scale(sws, src, src_stride, 0, 480, dst, dst_stride);
    benchmark::DoNotOptimize(y.data());
  }
  sws_freeContext(sws);
}
BENCHMARK(BM_SwscaleRgbaToYuv420)
    ->Arg(SWS_BICUBIC)
    ->Arg(SWS_FAST_BILINEAR)
    ->Arg(SWS_POINT)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
