// Synthesis benchmarks (targets: the whole Gurley Brown utterance without speech < 5 ms, with
// flite < 300 ms, peak memory < 100 MB). Run: ./lab bench
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "synth/agent.h"
#include "synth/apml.h"
#include "synth/lexicon.h"
#include "synth/speech.h"
#include "synth/synthesize.h"
#include "tests/test_data.h"

using namespace gesturelab::synth;

namespace {

struct Fixture {
  Apml apml = loadApml(gesturelab::test_data::dataDir().utterance("gurley_brown"));
  Lexicon lexicon = Lexicon::load(gesturelab::test_data::dataDir().lexiconDir());
  AgentProfile agent = loadAgentProfile(gesturelab::test_data::dataDir().agentFile());
  SpeechTiming speech = synthesizeSpeech(apml.words, SpeechOptions{false});
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

double peakRssMb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

void BM_SynthesizeWithoutSpeech(benchmark::State& state) {
  const Fixture& f = fixture();
  Expressivity e = f.agent.defaults;
  e.oac = 1.0;
  for (auto _ : state)
    benchmark::DoNotOptimize(synthesize(f.apml, f.speech, f.lexicon, f.agent, e));
  state.counters["frames"] =
      static_cast<double>(synthesize(f.apml, f.speech, f.lexicon, f.agent, e).frames.size());
  state.counters["peak_rss_MB"] = peakRssMb();
}
BENCHMARK(BM_SynthesizeWithoutSpeech)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

void BM_SynthesizeWithFlite(benchmark::State& state) {
  const Fixture& f = fixture();
  Expressivity e = f.agent.defaults;
  e.oac = 1.0;
  for (auto _ : state) {
    const SpeechTiming speech = synthesizeSpeech(f.apml.words, SpeechOptions{true});
    benchmark::DoNotOptimize(synthesize(f.apml, speech, f.lexicon, f.agent, e));
  }
  state.counters["peak_rss_MB"] = peakRssMb();
}
BENCHMARK(BM_SynthesizeWithFlite)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

void BM_Speech(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state)
    benchmark::DoNotOptimize(synthesizeSpeech(f.apml.words, SpeechOptions{true}));
}
BENCHMARK(BM_Speech)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly();

}  // namespace

BENCHMARK_MAIN();
