#include "cli/compare_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <string_view>
#include <tuple>
#include <utility>

#include "cli/study_simulate_command.h"
#include "study/observer.h"
#include "study/simulate.h"
#include "synth/apml.h"
#include "synth/error.h"
#include "synth/export.h"
#include "synth/expressivity.h"
#include "synth/lexicon.h"
#include "synth/speech.h"
#include "synth/synthesize.h"
#include "synth/xml_reader.h"

namespace fs = std::filesystem;

namespace gesturelab::cli {

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

// "WxH" -> width, height, both positive.
std::pair<int, int> parseCompareSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') ||
      w <= 0 || h <= 0)
    throw synth::SynthError("--size '" + s +
                            "': expected WIDTHxHEIGHT, both positive, e.g. 640x480");
  return {w, h};
}

std::string describeSetting(const std::string& s) { return s.empty() ? "neutral" : s; }

// The synthesis of `gesturelab synth` and `features` (synth::synthesizeFile's steps: the APML,
// flite's timing without audio, then synth::synthesize), with the lexicon and agent loaded once
// and each utterance's APML and speech timing computed once for all its settings.
class Synthesizer {
 public:
  Synthesizer(const synth::DataDir& data, const CompareCommand& cc)
      : data_(data),
        lexicon_(synth::Lexicon::load(cc.lexicon.empty() ? data.lexiconDir() : cc.lexicon)),
        agent_(synth::loadAgentProfile(cc.agent_file.empty() ? data.agentFile() : cc.agent_file)) {
    if (!cc.model.empty()) agent_.model = synth::parseModel(cc.model, "--model");
    options_.fps = cc.fps;
    options_.seed = cc.seed;
  }

  // `what` names the setting in errors ("--a 'spc=1'").
  synth::Animation run(const std::string& utterance, const ExpressivityOptions& setting,
                       const std::string& what) {
    synth::Expressivity expr;
    try {
      expr = setting.resolve(agent_, data_);
    } catch (const synth::SynthError& e) {
      if (e.location().file.empty()) throw synth::SynthError(what + ": " + e.message());
      throw synth::SynthError(e.location(), what + ": " + e.message());
    }
    auto it = utterances_.find(utterance);
    if (it == utterances_.end()) {
      Utterance u{synth::loadApml(utterance), {}};
      synth::SpeechOptions so;
      so.audio = false;
      u.speech = synth::synthesizeSpeech(u.apml.words, so);
      it = utterances_.emplace(utterance, std::move(u)).first;
    }
    return synth::synthesize(it->second.apml, it->second.speech, lexicon_, agent_, expr, options_);
  }

  synth::Model model() const { return agent_.model; }
  // The agent's own value of a dimension (what "neutral" is).
  double neutral(std::string_view dimension) const {
    synth::Expressivity e = agent_.defaults;
    return e[dimension];
  }

 private:
  struct Utterance {
    synth::Apml apml;
    synth::SpeechTiming speech;
  };
  const synth::DataDir& data_;
  synth::Lexicon lexicon_;
  synth::AgentProfile agent_;
  synth::SynthesisOptions options_;
  std::map<std::string, Utterance> utterances_;
};

// A CSV number: 6 significant digits ("%g"), as in the features' CSV.
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

double featureDelta(const synth::ScreenDifference& d, const std::string& name) {
  for (const synth::FeatureDelta& f : d.features)
    if (f.name == name) return f.delta;
  throw synth::SynthError("compare: no feature '" + name + "'");
}

void printCsv(std::ostream& out, const std::vector<ComparisonRow>& rows, bool sweep) {
  out << (sweep ? "utterance,dimension,value" : "a,b")
      << ",width,height,rest_threshold_m,frames_compared,frames_total,mean_px,wrist_px,p95_px,"
         "max_px,right_hand_px,left_hand_px,closure_diff";
  for (const synth::FeatureDelta& f : rows.front().diff.features) out << ",delta_" << f.name;
  out << "\n";
  for (const ComparisonRow& r : rows) {
    const synth::ScreenDifference& d = r.diff;
    if (sweep) {
      out << csvField(r.utterance) << "," << r.dimension << "," << num(r.value);
    } else {
      out << csvField(r.a) << "," << csvField(r.b);
    }
    out << "," << d.width << "," << d.height << "," << num(d.rest_threshold) << ","
        << d.frames_compared << "," << d.frames_total << "," << num(d.mean_px) << ","
        << num(d.wrist_px) << "," << num(d.p95_px) << "," << num(d.max_px) << ","
        << num(d.hand_px[0]) << "," << num(d.hand_px[1]) << "," << num(d.closure_diff);
    for (const synth::FeatureDelta& f : d.features) out << "," << num(f.delta);
    out << "\n";
  }
}

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string header(const synth::ScreenDifference& d) {
  return format(
      "at %dx%d px; frames counted: a wrist of A or of B more than %g m from that animation's "
      "first-frame position\n",
      d.width, d.height, d.rest_threshold);
}

void printSweepTable(std::ostream& out, const std::vector<ComparisonRow>& rows) {
  out << "visibility against neutral (A = the agent's defaults, B = one dimension changed) "
      << header(rows.front().diff);
  out << format("%-16s %-3s %6s %9s %8s %8s %8s %8s  %s\n", "utterance", "dim", "value", "frames",
                "mean_px", "wrist_px", "p95_px", "closure", "own feature deltas (B-A)");
  for (const ComparisonRow& r : rows) {
    const synth::ScreenDifference& d = r.diff;
    std::string deltas;
    for (const std::string& f : synth::dimensionFeatures(r.dimension))
      deltas += (deltas.empty() ? "" : "  ") + f + " " + format("%+.4g", featureDelta(d, f));
    out << format("%-16s %-3s %6.2f %4d/%-4d %8.2f %8.2f %8.2f %8.3f  %s\n", r.utterance.c_str(),
                  r.dimension.c_str(), r.value, d.frames_compared, d.frames_total, d.mean_px,
                  d.wrist_px, d.p95_px, d.closure_diff, deltas.c_str());
  }
}

void printReport(std::ostream& out, const ComparisonRow& r) {
  const synth::ScreenDifference& d = r.diff;
  out << "A: " << r.a << "\nB: " << r.b << "\n";
  out << "screen difference " << header(d);
  out << format("  %-26s %9d of %d\n", "frames_compared", d.frames_compared, d.frames_total);
  const std::pair<const char*, double> measures[] = {{"mean_px", d.mean_px},
                                                     {"wrist_px", d.wrist_px},
                                                     {"p95_px", d.p95_px},
                                                     {"max_px", d.max_px},
                                                     {"right_hand_px", d.hand_px[0]},
                                                     {"left_hand_px", d.hand_px[1]},
                                                     {"closure_diff", d.closure_diff}};
  for (const auto& [name, v] : measures) out << format("  %-26s %12.4g\n", name, v);
  out << format("  %-26s %12s %12s %12s\n", "feature", "A", "B", "B-A");
  for (const synth::FeatureDelta& f : d.features)
    out << format("  %-26s %12.4g %12.4g %+12.4g\n", f.name.c_str(), f.a, f.b, f.delta);
}

}  // namespace

ExpressivityOptions parseSetting(const std::string& setting, const std::string& what) {
  ExpressivityOptions eo;
  const std::string whole = trim(setting);
  if (whole.empty() || whole == "neutral") return eo;
  const std::string where = what + " '" + setting + "'";
  std::set<std::string> seen;
  std::size_t start = 0;
  while (start <= whole.size()) {
    const std::size_t comma = std::min(whole.find(',', start), whole.size());
    const std::string item = trim(std::string_view(whole).substr(start, comma - start));
    start = comma + 1;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw synth::SynthError(where + ": item '" + item +
                              "' is not KEY=VALUE (keys: oac, spc, tmp, flt, pwr, rep, preset)");
    }
    const std::string key = trim(std::string_view(item).substr(0, eq));
    const std::string value = trim(std::string_view(item).substr(eq + 1));
    if (!seen.insert(key).second)
      throw synth::SynthError(where + ": key '" + key + "' given twice");
    if (key == "preset") {
      if (value.empty()) throw synth::SynthError(where + ": key 'preset' has no value");
      eo.preset = value;
      continue;
    }
    std::size_t dim = synth::kDimensionCount;
    for (std::size_t i = 0; i < synth::kDimensionCount; ++i)
      if (synth::Expressivity::kNames[i] == key) dim = i;
    if (dim == synth::kDimensionCount) {
      throw synth::SynthError(where + ": unknown key '" + key +
                              "' (expected oac, spc, tmp, flt, pwr, rep or preset)");
    }
    const std::optional<double> v = synth::parseNumber(value);
    if (!v) throw synth::SynthError(where + ": key '" + key + "': '" + value + "' is not a number");
    const auto [lo, hi] = synth::Expressivity::range(key);
    if (*v < lo || *v > hi) {
      throw synth::SynthError(where + ": key '" + key + "': " + value + " is outside [" +
                              synth::formatNumber(lo) + ", " + synth::formatNumber(hi) + "]");
    }
    eo.values[dim] = *v;
  }
  return eo;
}

std::vector<double> sweepValues(std::string_view dimension) {
  if (dimension == "oac") return {0.2, 1.0};
  synth::Expressivity::range(dimension);  // throws for an unknown name
  return {-1.0, 1.0};
}

void printSignatures(std::ostream& out, const std::vector<SignatureTable>& tables, bool csv) {
  if (csv) {
    out << "model,utterance,dimension,value";
    for (std::string_view c : synth::kCueNames) out << "," << c;
    out << "\n";
    for (const SignatureTable& t : tables) {
      out << t.model << "," << csvField(t.utterance) << ",neutral,0";
      for (double v : t.neutral) out << "," << num(v);
      out << "\n";
      for (const synth::SignatureRow& r : t.rows) {
        out << t.model << "," << csvField(t.utterance) << "," << r.dimension << "," << num(r.value);
        for (double v : r.change) out << "," << num(v);
        out << "\n";
      }
    }
    return;
  }
  for (const SignatureTable& t : tables) {
    out << "Signature matrix: " << t.utterance << ", model " << t.model
        << " (relative change of each cue against neutral, %)\n";
    out << format("  %-10s", "");
    for (std::string_view c : synth::kCueNames)
      out << format(" %12.*s", static_cast<int>(c.size()), c.data());
    out << "\n";
    out << format("  %-10s", "neutral");
    for (double v : t.neutral) out << format(" %12.4g", v);
    out << "\n";
    for (const synth::SignatureRow& r : t.rows) {
      out << format("  %-10s", (r.dimension + " " + synth::formatNumber(r.value)).c_str());
      for (std::size_t c = 0; c < synth::kCueCount; ++c) {
        const bool own = synth::kCueOwners[c] == r.dimension;
        out << format(" %11.1f%s", 100.0 * r.change[c], own ? "*" : " ");
      }
      out << "\n";
    }
    out << "  owner's smaller change / largest other's:";
    for (std::size_t c = 0; c < synth::kCueCount; ++c) {
      if (synth::kCueOwners[c].empty()) continue;
      const synth::CueOwnership& co = t.ownership.cues[c];
      out << " " << synth::kCueNames[c] << " "
          << (std::isinf(co.margin) ? std::string("inf") : format("%.2f", co.margin));
      if (!co.rival.empty() && !(co.low && co.high)) out << " (" << co.rival << ")";
    }
    out << "\n  owned:";
    for (const synth::Verdict& v : t.ownership.verdicts)
      out << " " << v.dimension << " " << v.cue << (v.owned ? " yes;" : " NO;");
    out << "\n\n";
  }
}

void printObserver(std::ostream& out, const std::vector<ObserverTable>& tables, bool csv) {
  const study::ObserverModel model = study::cameraObserverModel();
  if (csv) {
    out << "model,utterance,dimension,value,cue,neutral,end,z\n";
    for (const ObserverTable& t : tables)
      for (const ObserverTable::Row& r : t.rows)
        for (int c = 0; c < 6; ++c)
          out << t.model << "," << csvField(t.utterance) << "," << study::kDimensions[r.dimension]
              << "," << num(r.value) << "," << study::kDimensions[c] << "," << num(t.neutral[c])
              << "," << num(r.cues[c]) << "," << num((r.cues[c] - t.neutral[c]) / model.jnd[c])
              << "\n";
    return;
  }
  std::vector<study::LabelledPair> pairs;
  for (const ObserverTable& t : tables) {
    out << "Camera observer: " << t.utterance << ", model " << t.model
        << " (cue change against neutral, in jnds; * the dimension's own cue)\n";
    out << format("  %-10s", "");
    for (std::string_view d : study::kDimensions) out << format(" %8.*s", 3, d.data());
    out << "\n";
    for (const ObserverTable::Row& r : t.rows) {
      const std::string name =
          std::string(study::kDimensions[r.dimension]) + " " + synth::formatNumber(r.value);
      out << format("  %-10s", name.c_str());
      for (int c = 0; c < 6; ++c)
        out << format(" %7.2f%s", (r.cues[c] - t.neutral[c]) / model.jnd[c],
                      c == r.dimension ? "*" : " ");
      out << "\n";
      const bool up = r.increase;
      pairs.push_back({t.neutral, r.cues, r.dimension, up});
      pairs.push_back({r.cues, t.neutral, r.dimension, !up});
    }
    out << "\n";
  }
  if (pairs.empty()) return;
  // The confusion by the same Monte Carlo as study::expectedRates (its draws and seed).
  std::array<std::array<double, 6>, 6> confusion{};
  std::array<int, 6> count{};
  study::ObserverNoise noise(kExpectationSeed);
  for (const study::LabelledPair& p : pairs) {
    for (int k = 0; k < kExpectationDraws; ++k) {
      std::array<double, 6> e{};
      for (double& v : e) v = noise.normal();
      confusion[p.dimension][study::chooseWith(model, p.a, p.b, e).dimension] += 1;
    }
    ++count[p.dimension];
  }
  const study::ExpectedRates r =
      study::expectedRates(model, pairs, kExpectationDraws, kExpectationSeed);
  out << "Expected answers of the camera observer (sigma " << model.sigma << ", " << pairs.size()
      << " ordered pairs against neutral, " << kExpectationDraws
      << " draws each), % of each changed dimension's pairs\n";
  out << format("  %-10s", "changed");
  for (std::string_view d : study::kDimensions) out << format(" %7.*s", 3, d.data());
  out << format(" %9s\n", "direction");
  for (int d = 0; d < 6; ++d) {
    if (count[d] == 0) continue;
    out << format("  %-10.*s", 3, study::kDimensions[d].data());
    for (int a = 0; a < 6; ++a)
      out << format(" %6.1f%s", 100 * confusion[d][a] / (count[d] * kExpectationDraws),
                    a == d ? "*" : " ");
    out << format(" %8.1f%%\n", 100 * r.direction[d]);
  }
  out << format("  %-10s %6.1f%% right, %.1f%% of those in the right direction\n", "all",
                100 * r.all_rate, 100 * r.all_direction);
}

void printComparisons(std::ostream& out, const std::vector<ComparisonRow>& rows, bool sweep,
                      bool csv) {
  if (rows.empty()) return;
  if (csv) {
    printCsv(out, rows, sweep);
  } else if (sweep) {
    printSweepTable(out, rows);
  } else {
    for (const ComparisonRow& r : rows) printReport(out, r);
  }
}

CLI::App* CompareCommand::add(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "screen-space difference of two animations: the mean pixel distance between their hands");
  cmd->add_option("input", inputs,
                  "A.json B.json (animation files), or UTTERANCE.apml (several with --sweep)")
      ->required();
  a_opt_ = cmd->add_option("--a", a,
                           "SETTING of A for an utterance: KEY=VALUE,... (oac, spc, tmp, flt, "
                           "pwr, rep, preset=NAME[:S]); default: neutral (the agent's defaults)");
  b_opt_ = cmd->add_option("--b", b, "SETTING of B (as --a)");
  cmd->add_flag("--observer", observer,
                "the camera observer's cue changes (in jnds) for every dimension at both ends "
                "against neutral, and its expected answers (use --size of the set)");
  cmd->add_flag("--signatures", signatures,
                "the signature matrix: every dimension at both ends against neutral, the "
                "relative change of every cue (tempo, extent, acceleration, continuity, "
                "retractions, strokes, closure), and whether each cue's owner moves it at "
                "least twice as much as any other dimension");
  cmd->add_flag("--sweep", sweep,
                "every dimension at both ends (oac 0.2 and 1, the others -1 and +1) against "
                "neutral, one row each");
  cmd->add_option("--size", size, "image size WxH the pixels are measured in")
      ->capture_default_str();
  cmd->add_option("--rest-threshold", rest_threshold,
                  "m: frames count when a wrist is further than this from its first-frame "
                  "position")
      ->capture_default_str();
  cmd->add_flag("--csv", csv, "print CSV");
  cmd->add_option("--lexicon", lexicon, "gesture lexicon directory (default: built-in)");
  cmd->add_option("--agent", agent_file, "agent profile XML (default: the shipped profile)");
  cmd->add_option("--model", model,
                  "expressivity model of both animations: paper2005 or gesturelab (default: the "
                  "agent profile's)");
  cmd->add_option("--fps", fps, "frames per second of the synthesis")
      ->check(CLI::Range(synth::kMinSynthesisFps, synth::kMaxSynthesisFps))
      ->capture_default_str();
  cmd->add_option("--seed", seed, "seed of the ADDNOISE hold noise")->capture_default_str();
  return cmd;
}

int CompareCommand::run(const std::function<synth::DataDir()>& data, std::ostream& out) const {
  synth::CompareOptions options;
  std::tie(options.width, options.height) = parseCompareSize(size);
  options.rest_threshold = rest_threshold;
  const bool settings_given = a_opt_->count() > 0 || b_opt_->count() > 0;
  std::size_t json = 0;
  for (const std::string& in : inputs) json += fs::path(in).extension() == ".json" ? 1 : 0;

  std::vector<ComparisonRow> rows;
  if (observer) {
    if (json > 0 || settings_given || sweep || signatures)
      throw synth::SynthError(
          "compare: --observer takes utterances and compares against neutral; --a, --b, "
          "--sweep, --signatures and animation files do not apply");
    const synth::DataDir dir = data();
    Synthesizer synth(dir, *this);
    const auto cues = [&](const synth::Animation& a) {
      return study::screenCues(handTracks(a, options.width, options.height));
    };
    std::vector<ObserverTable> tables;
    for (const std::string& utt : inputs) {
      ObserverTable t;
      t.utterance = fs::path(utt).stem().string();
      t.model = std::string(synth::toString(synth.model()));
      t.neutral = cues(synth.run(utt, {}, "neutral"));
      for (std::size_t d = 0; d < synth::Expressivity::kNames.size(); ++d) {
        const std::string_view dim = synth::Expressivity::kNames[d];
        for (double v : sweepValues(dim)) {
          const std::string setting = std::string(dim) + "=" + synth::formatNumber(v);
          t.rows.push_back({static_cast<int>(d), v, v > synth.neutral(dim),
                            cues(synth.run(utt, parseSetting(setting, "--observer"), setting))});
        }
      }
      tables.push_back(std::move(t));
    }
    printObserver(out, tables, csv);
    return 0;
  }
  if (signatures) {
    if (json > 0 || settings_given || sweep)
      throw synth::SynthError(
          "compare: --signatures takes utterances and compares against neutral; --a, --b, "
          "--sweep and animation files do not apply");
    const synth::DataDir dir = data();
    Synthesizer synth(dir, *this);
    std::vector<SignatureTable> tables;
    for (const std::string& utt : inputs) {
      SignatureTable t;
      t.utterance = fs::path(utt).stem().string();
      t.model = std::string(synth::toString(synth.model()));
      const synth::Animation neutral = synth.run(utt, {}, "neutral");
      t.neutral = synth::computeCues(neutral);
      for (std::string_view dim : synth::Expressivity::kNames) {
        for (double v : sweepValues(dim)) {
          const std::string setting = std::string(dim) + "=" + synth::formatNumber(v);
          const synth::Animation b = synth.run(utt, parseSetting(setting, "--signatures"), setting);
          t.rows.push_back({std::string(dim), v, synth::cueChange(neutral, b)});
        }
      }
      t.ownership = synth::checkOwnership(t.rows);
      tables.push_back(std::move(t));
    }
    printSignatures(out, tables, csv);
    return 0;
  }
  if (json > 0) {
    if (inputs.size() != 2 || json != 2) {
      throw synth::SynthError(
          "compare: give two animation files (A.json B.json) or utterances, not a mix");
    }
    if (sweep || settings_given || !model.empty()) {
      throw synth::SynthError(
          "compare: --a, --b, --sweep and --model apply to an utterance, not to animation files");
    }
    const synth::Animation a = synth::readAnimationJson(inputs[0]);
    const synth::Animation b = synth::readAnimationJson(inputs[1]);
    options.label_a = inputs[0];
    options.label_b = inputs[1];
    rows.push_back({"", "", 0, inputs[0], inputs[1], synth::compareAnimations(a, b, options)});
  } else if (sweep) {
    if (settings_given)
      throw synth::SynthError(
          "compare: --sweep compares against neutral; "
          "--a and --b do not apply");
    const synth::DataDir dir = data();
    Synthesizer synth(dir, *this);
    for (const std::string& utt : inputs) {
      const synth::Animation neutral = synth.run(utt, {}, "neutral");
      const std::string name = fs::path(utt).stem().string();
      for (std::string_view dim : synth::Expressivity::kNames) {
        for (double v : sweepValues(dim)) {
          const std::string setting = std::string(dim) + "=" + synth::formatNumber(v);
          const synth::Animation b = synth.run(utt, parseSetting(setting, "--sweep"), setting);
          options.label_a = utt + " (neutral)";
          options.label_b = utt + " (" + setting + ")";
          rows.push_back({name, std::string(dim), v, "neutral", setting,
                          synth::compareAnimations(neutral, b, options)});
        }
      }
    }
  } else {
    if (inputs.size() != 1) {
      throw synth::SynthError("compare: one utterance at a time with --a/--b (" +
                              std::to_string(inputs.size()) + " given; --sweep takes several)");
    }
    const ExpressivityOptions sa = parseSetting(a, "--a"), sb = parseSetting(b, "--b");
    const synth::DataDir dir = data();
    Synthesizer synth(dir, *this);
    const std::string wa = "--a '" + a + "'", wb = "--b '" + b + "'";
    const synth::Animation anim_a = synth.run(inputs[0], sa, wa);
    const synth::Animation anim_b = synth.run(inputs[0], sb, wb);
    options.label_a = inputs[0] + " (" + describeSetting(a) + ")";
    options.label_b = inputs[0] + " (" + describeSetting(b) + ")";
    rows.push_back({"", "", 0, options.label_a, options.label_b,
                    synth::compareAnimations(anim_a, anim_b, options)});
  }
  printComparisons(out, rows, sweep, csv);
  return 0;
}

}  // namespace gesturelab::cli
