// `gesturelab`: the one executable. Wires the modules together, nothing else (docs/design.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cli/analyze_command.h"
#include "cli/compare_command.h"
#include "cli/data_lookup.h"
#include "cli/expressivity_options.h"
#include "cli/stimuli_command.h"
#include "cli/study_command.h"
#include "cli/study_export_command.h"
#include "cli/study_serve_command.h"
#include "cli/study_simulate_command.h"
#include "render/clip.h"
#include "render/composite.h"
#include "render/encoder.h"
#include "render/error.h"
#include "render/gl_context.h"
#include "render/limits.h"
#include "render/stills.h"
#include "stimuli/error.h"
#include "synth/data_dir.h"
#include "synth/error.h"
#include "synth/export.h"
#include "synth/features.h"
#include "synth/lexicon.h"
#include "synth/synthesize.h"

namespace fs = std::filesystem;
using namespace gesturelab;

namespace {

// The options' defaults are the library structs' own, written once there.
const synth::SynthesisOptions kSynthesisDefaults{};
const render::EncodeOptions kEncodeDefaults{};
const render::RenderOptions kRenderDefaults{};

struct SynthCommand {
  std::string utterance;
  std::vector<std::string> outputs;
  std::string wav;
  std::string lexicon;
  int fps = kSynthesisDefaults.fps;
  std::uint64_t seed = kSynthesisDefaults.seed;
  cli::ExpressivityOptions expr;
};

void checkOutputPath(const std::string& path, const std::vector<std::string>& allowed) {
  const std::string ext = fs::path(path).extension().string();
  bool ok = false;
  for (const std::string& a : allowed) ok = ok || ext == a;
  if (!ok) {
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw synth::SynthError(synth::SourceLocation{path, 0, 0},
                            "unsupported output extension '" + ext + "' (expected " + list + ")");
  }
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    throw synth::SynthError(synth::SourceLocation{path, 0, 0},
                            "output directory '" + dir.string() + "' does not exist");
}

synth::Animation runSynthesis(const std::string& utterance, const cli::ExpressivityOptions& eo,
                              const synth::AgentProfile& agent, const std::string& lexicon_dir,
                              const synth::DataDir& data, int fps, std::uint64_t seed, bool audio) {
  const synth::Expressivity expr = eo.resolve(agent, data);
  const synth::Lexicon lexicon =
      synth::Lexicon::load(lexicon_dir.empty() ? data.lexiconDir() : lexicon_dir);
  synth::SynthesisOptions so;
  so.fps = fps;
  so.seed = seed;
  return synth::synthesizeFile(utterance, lexicon, agent, expr, audio, so);
}

synth::Animation runSynthesis(const std::string& utterance, const cli::ExpressivityOptions& eo,
                              const std::string& lexicon_dir, const synth::DataDir& data, int fps,
                              std::uint64_t seed, bool audio) {
  return runSynthesis(utterance, eo, eo.loadAgent(data), lexicon_dir, data, fps, seed, audio);
}

void printFeatures(const std::vector<std::pair<std::string, const synth::Animation*>>& anims,
                   bool csv) {
  std::vector<std::vector<std::pair<std::string, double>>> rows;
  for (const auto& [name, a] : anims)
    rows.push_back(synth::featureList(synth::computeFeatures(*a)));
  if (csv) {
    std::cout << "feature";
    for (const auto& [name, a] : anims) std::cout << "," << name;
    std::cout << "\n";
    for (size_t i = 0; i < rows[0].size(); ++i) {
      std::cout << rows[0][i].first;
      for (const auto& r : rows) std::cout << "," << r[i].second;
      std::cout << "\n";
    }
    return;
  }
  std::printf("  %-26s", "feature");
  for (const auto& [name, a] : anims) std::printf(" %12s", name.c_str());
  std::printf("\n");
  for (size_t i = 0; i < rows[0].size(); ++i) {
    std::printf("  %-26s", rows[0][i].first.c_str());
    for (const auto& r : rows) std::printf(" %12.4g", r[i].second);
    std::printf("\n");
  }
}

void printSummary(const synth::Animation& a, const std::string& label) {
  std::printf("%s: %zu words, %.2f s, %zu frames at %d fps, %zu gestures\n", label.c_str(),
              a.speech.words.size(), a.duration, a.frames.size(), a.fps, a.gestures.size());
  std::printf("  expressivity:");
  for (std::string_view n : synth::Expressivity::kNames)
    std::printf(" %.*s=%.2f", static_cast<int>(n.size()), n.data(), a.expressivity[n]);
  std::printf(" (model %.*s)\n", static_cast<int>(synth::toString(a.model).size()),
              synth::toString(a.model).data());
  for (const synth::AnimatedGesture& g : a.gestures) {
    const auto& w = a.speech.words[g.affiliate_word];
    std::printf("  %-22s on \"%s\" (stress %.2f s, intensity %.2f)%s\n", g.id.c_str(),
                w.text.c_str(), w.stress_time, g.tag_intensity, g.retracts ? " -> rest" : "");
    std::printf("      ");
    for (const synth::PhaseSpan& p : g.phases) {
      const std::string_view t = synth::toString(p.type);
      std::printf(" %.*s %.2f-%.2f", static_cast<int>(t.size()), t.data(), p.start, p.end);
    }
    std::printf("\n");
  }
}

struct RenderCommand {
  std::string utterance;
  std::string out, raw, still, contact_sheet;
  std::string size =
      std::to_string(kEncodeDefaults.width) + "x" + std::to_string(kEncodeDefaults.height);
  std::string x264_preset = kEncodeDefaults.preset;
  std::string lexicon;
  std::string gl = "auto";  // render::parseGlBackend's names
  int fps = kEncodeDefaults.fps, crf = kEncodeDefaults.crf, samples = kRenderDefaults.samples;
  std::uint64_t seed = kSynthesisDefaults.seed;
  bool flat = false;
  cli::ExpressivityOptions expr;
};

// "WxH" -> width, height (render::validate checks the values).
std::pair<int, int> parseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X'))
    throw render::RenderError("--size '" + s + "': expected WIDTHxHEIGHT, e.g. 640x480");
  return {w, h};
}

int runRender(const RenderCommand& rc, const synth::DataDir& data) {
  render::ClipOptions options;
  std::tie(options.encode.width, options.encode.height) = parseSize(rc.size);
  options.encode.fps = rc.fps;
  options.encode.crf = rc.crf;
  options.encode.preset = rc.x264_preset;
  options.render.flat_colour = rc.flat;
  options.render.samples = rc.samples;
  options.render.gl_backend = render::parseGlBackend(rc.gl);
  options.raw_path = rc.raw;
  options.still_path = rc.still;
  render::validate(options.encode);
  if (rc.out.empty() && rc.raw.empty())
    throw render::RenderError("nothing to write: give --out FILE.mp4 or --raw FILE");
  // The raw frames are written instead of the MP4 (render::ClipOptions::raw_path): with both,
  // one of the two files asked for would silently not be written.
  if (!rc.out.empty() && !rc.raw.empty())
    throw render::RenderError("--raw",
                              "writes the raw RGBA frames instead of the MP4: give --out "
                              "FILE.mp4 or --raw FILE, not both");
  if (!rc.out.empty()) checkOutputPath(rc.out, {".mp4"});
  if (!rc.still.empty()) checkOutputPath(rc.still, {".png"});
  if (!rc.contact_sheet.empty()) checkOutputPath(rc.contact_sheet, {".png"});
  // The renderer is set up (on a thread of its own) while flite and the planners run.
  const synth::AgentProfile agent = rc.expr.loadAgent(data);
  const synth::Animation anim = renderClip(
      synth::Skeleton::build(agent.body),
      [&] {
        return runSynthesis(rc.utterance, rc.expr, agent, rc.lexicon, data, rc.fps, rc.seed, true);
      },
      options, rc.out);
  if (!rc.contact_sheet.empty()) {
    render::RenderOptions ro = options.render;
    ro.width = options.encode.width;
    ro.height = options.encode.height;
    render::writeContactSheet(anim, ro, 4, 320, rc.contact_sheet);
  }
  return 0;
}

int demo(const std::string& out_dir, const synth::DataDir& data) {
  fs::create_directories(out_dir);
  const std::string utterance = data.utterance("gurley_brown");
  std::printf("GestureLab demo: %s\n\n", utterance.c_str());
  cli::ExpressivityOptions neutral, abrupt;
  abrupt.preset = "abrupt";
  const synth::Animation a_neutral = runSynthesis(utterance, neutral, "", data, 25, 1, true);
  const synth::Animation a_abrupt = runSynthesis(utterance, abrupt, "", data, 25, 1, true);
  std::printf("speech (flite):");
  for (size_t i = 0; i < a_neutral.speech.words.size(); ++i) {
    const auto& w = a_neutral.speech.words[i];
    std::printf("%s %s %.2f", i % 6 == 0 ? "\n " : ",", w.text.c_str(), w.start);
    if (!a_neutral.word_accents[i].empty()) std::printf("[%s]", a_neutral.word_accents[i].c_str());
  }
  std::printf("\n\n");
  printSummary(a_neutral, "neutral");
  std::printf("\n");
  printSummary(a_abrupt, "abrupt");
  std::printf("\nmotion features:\n");
  printFeatures({{"neutral", &a_neutral}, {"abrupt", &a_abrupt}}, false);
  for (const auto& [name, a] : {std::pair{"neutral", &a_neutral}, std::pair{"abrupt", &a_abrupt}}) {
    for (const char* ext : {".json", ".bvh", ".bap"})
      synth::writeAnimation(*a, out_dir + "/" + name + ext);
    synth::writeWav(a->speech, out_dir + "/" + name + ".wav");
  }
  // The clips a study would show: each alone, the forced-choice pair, and their stills.
  render::ClipOptions clip;
  clip.encode.width = 640;
  clip.encode.height = 480;
  for (const auto& [name, a] : {std::pair{"neutral", &a_neutral}, std::pair{"abrupt", &a_abrupt}}) {
    render::ClipOptions o = clip;
    o.still_path = out_dir + "/" + name + ".png";
    render::renderClip(*a, o, out_dir + "/" + name + ".mp4");
    render::RenderOptions ro;
    render::writeContactSheet(*a, ro, 4, 320, out_dir + "/" + name + "_sheet.png");
  }
  clip.encode.width = 480;
  clip.encode.height = 360;
  render::renderPaired(a_neutral, a_abrupt, render::PairLayout::SideBySide, clip,
                       out_dir + "/pair_neutral_abrupt.mp4");
  std::printf(
      "\nwrote %s/{neutral,abrupt}.{json,bvh,bap,wav,mp4,png}, {neutral,abrupt}_sheet.png,\n"
      "      pair_neutral_abrupt.mp4 (A = neutral, B = abrupt)\n",
      out_dir.c_str());
  cli::stimuliDemo(out_dir, data);
  cli::demoStudy(out_dir, data, std::cout);
  return 0;
}

// The data directory as --data, $GESTURELAB_DATA and the executable's location resolve it
// (cli/data_lookup.h). data_flag: the --data option (given when its count is not 0);
// data_option: its value.
cli::FoundData findData(const CLI::Option& data_flag, const std::string& data_option) {
  cli::DataLookup lookup;
  if (data_flag.count() > 0) lookup.option = data_option;
  if (const char* env = std::getenv("GESTURELAB_DATA"); env != nullptr)
    lookup.environment = std::string(env);
  lookup.executable = cli::currentExecutable();
  return cli::findDataDir(lookup);
}

// `gesturelab --version`: "gesturelab VERSION", then one line per runtime component
// ("data: DIR (from SOURCE)"). Exits 1 when the data directory cannot be found.
// The version, the data directory in use and where it came from, and the GL backends (which one
// `--gl auto` takes, and what each is on this machine). Exit status 1 when no data is found.
int printVersion(const CLI::Option& data_flag, const std::string& data_option) {
  std::printf("gesturelab %s\n", GESTURELAB_VERSION);
  int status = 0;
  try {
    const cli::FoundData found = findData(data_flag, data_option);
    std::printf("data: %s (from %.*s)\n", found.dir.root().c_str(),
                static_cast<int>(cli::describe(found.source).size()),
                cli::describe(found.source).data());
  } catch (const synth::SynthError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "gesturelab: error: %s\n", e.what());
    status = 1;
  }
  std::printf("%s\n", render::glBackendReport().c_str());
  return status;
}

// Thrown by the --version flag's callback, which CLI11 runs before it checks that a subcommand
// was given.
struct VersionRequested {};

CLI::App* addSynthCommand(CLI::App& app, SynthCommand& sc) {
  CLI::App* synth_cmd = app.add_subcommand("synth", "synthesize an APML utterance to an animation");
  synth_cmd->add_option("utterance", sc.utterance, "UTTERANCE.apml")->required();
  synth_cmd->add_option("--out,-o", sc.outputs, "output FILE.{json,bvh,bap} (repeatable)")
      ->required();
  synth_cmd->add_option("--wav", sc.wav, "also write the speech audio (16 kHz WAV)");
  synth_cmd->add_option("--lexicon", sc.lexicon, "gesture lexicon directory (default: built-in)");
  synth_cmd->add_option("--fps", sc.fps, "frames per second")
      ->check(CLI::Range(synth::kMinSynthesisFps, synth::kMaxSynthesisFps));
  synth_cmd->add_option("--seed", sc.seed, "seed of the ADDNOISE hold noise");
  sc.expr.add(*synth_cmd);
  return synth_cmd;
}

CLI::App* addFeaturesCommand(CLI::App& app, SynthCommand& fc, bool& csv) {
  CLI::App* feat_cmd =
      app.add_subcommand("features", "motion features of an animation (manipulation check)");
  feat_cmd->add_option("input", fc.utterance, "ANIMATION.json or UTTERANCE.apml")->required();
  feat_cmd->add_flag("--csv", csv, "print CSV");
  feat_cmd->add_option("--lexicon", fc.lexicon, "gesture lexicon directory (default: built-in)");
  fc.expr.add(*feat_cmd);
  return feat_cmd;
}

CLI::App* addRenderCommand(CLI::App& app, RenderCommand& rc) {
  CLI::App* render_cmd = app.add_subcommand(
      "render", "synthesize an utterance and render it to an MP4 clip with its speech");
  render_cmd->add_option("utterance", rc.utterance, "UTTERANCE.apml")->required();
  render_cmd->add_option("--out,-o", rc.out, "output FILE.mp4 (H.264 + AAC, faststart)");
  const auto range = [](int lo, int hi) { return std::to_string(lo) + ".." + std::to_string(hi); };
  render_cmd
      ->add_option(
          "--size", rc.size,
          "frame size WxH (even, " + range(render::kMinVideoSize, render::kMaxImageSize) + ")")
      ->capture_default_str();
  render_cmd
      ->add_option("--fps", rc.fps,
                   "frames per second (" + range(render::kMinVideoFps, render::kMaxVideoFps) + ")")
      ->capture_default_str();
  render_cmd
      ->add_option("--crf", rc.crf,
                   "x264 constant rate factor (" + range(render::kMinCrf, render::kMaxCrf) + ")")
      ->capture_default_str();
  render_cmd->add_option("--x264-preset", rc.x264_preset, "x264 preset (ultrafast .. placebo)")
      ->capture_default_str();
  render_cmd->add_option("--still", rc.still, "also write the frame at the first stroke end (PNG)");
  render_cmd->add_option("--contact-sheet", rc.contact_sheet,
                         "also write a contact sheet, one still per stroke end (PNG)");
  render_cmd->add_option(
      "--raw", rc.raw, "write raw RGBA frames here instead of the MP4 (no audio; not with --out)");
  render_cmd->add_option("--samples", rc.samples, "multisample antialiasing samples (0, 2 or 4)")
      ->capture_default_str();
  render_cmd->add_flag("--flat", rc.flat, "flat-colour test rendering (no shading)");
  render_cmd->add_option("--gl", rc.gl, "OpenGL backend: auto (OSMesa, else EGL), osmesa or egl")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& value) {
            try {
              render::parseGlBackend(value);
              return std::string();
            } catch (const render::RenderError& e) {
              return e.message();
            }
          },
          "auto|osmesa|egl"));
  render_cmd->add_option("--lexicon", rc.lexicon, "gesture lexicon directory (default: built-in)");
  render_cmd->add_option("--seed", rc.seed, "seed of the ADDNOISE hold noise");
  rc.expr.add(*render_cmd);
  return render_cmd;
}

using DataSource = std::function<synth::DataDir()>;

// `gesturelab synth`: the output paths are checked before anything is synthesized.
int runSynth(const SynthCommand& sc, const DataSource& data_dir) {
  for (const std::string& o : sc.outputs) checkOutputPath(o, {".json", ".bvh", ".bap"});
  if (!sc.wav.empty()) checkOutputPath(sc.wav, {".wav"});
  const synth::DataDir data = data_dir();
  const synth::Animation a =
      runSynthesis(sc.utterance, sc.expr, sc.lexicon, data, sc.fps, sc.seed, !sc.wav.empty());
  for (const std::string& o : sc.outputs) synth::writeAnimation(a, o);
  if (!sc.wav.empty()) synth::writeWav(a.speech, sc.wav);
  return 0;
}

// `gesturelab features`: of an animation file as it is, or of an utterance synthesized.
int runFeatures(const SynthCommand& fc, bool csv, const DataSource& data_dir) {
  const std::string ext = fs::path(fc.utterance).extension().string();
  synth::Animation a;
  if (ext == ".json") {
    // An animation file is measured as it is: the options that make one do not apply.
    if (fc.expr.given() || !fc.lexicon.empty())
      throw synth::SynthError(synth::SourceLocation{fc.utterance, 0, 0},
                              "features of an animation file: the expressivity options, "
                              "--model, --agent and --lexicon apply to an utterance only");
    a = synth::readAnimationJson(fc.utterance);
  } else {
    const synth::DataDir data = data_dir();
    a = runSynthesis(fc.utterance, fc.expr, fc.lexicon, data, 25, 1, false);
  }
  if (csv) {
    printFeatures({{"value", &a}}, true);
  } else {
    printFeatures({{fs::path(fc.utterance).filename().string(), &a}}, false);
  }
  return 0;
}

// Every subcommand: its options (filled in by the parse) and its CLI11 app.
struct Commands {
  SynthCommand sc, fc;
  bool csv = false;
  RenderCommand rc;
  cli::CompareCommand cc;
  cli::AnalyzeCommand ac;
  cli::StudyCommand stc;
  cli::StimuliCommand stic;
  cli::StudyServeCommand ssc;
  cli::StudyExportCommand sec;
  cli::StudySimulateCommand ssim;
  std::string demo_out = "out/demo";
  CLI::App *synth_cmd = nullptr, *feat_cmd = nullptr, *render_cmd = nullptr, *compare_cmd = nullptr,
           *analyze_cmd = nullptr, *stimuli_cmd = nullptr, *demo_cmd = nullptr;

  // Adds the subcommands to `app`, in the order --help lists them.
  void add(CLI::App& app) {
    synth_cmd = addSynthCommand(app, sc);
    feat_cmd = addFeaturesCommand(app, fc, csv);
    render_cmd = addRenderCommand(app, rc);
    compare_cmd = cc.add(app);
    analyze_cmd = ac.add(app);
    CLI::App* study_cmd = stc.add(app);
    stimuli_cmd = stic.add(app);
    ssc.add(*study_cmd);
    sec.add(*study_cmd);
    ssim.add(*study_cmd);
    demo_cmd = app.add_subcommand("demo", "the main job on built-in data");
    demo_cmd->add_option("--out", demo_out, "output directory")->capture_default_str();
  }

  // Runs the subcommand given; `data_dir` finds the data directory (when one is needed).
  int run(const DataSource& data_dir) {
    if (*synth_cmd) return runSynth(sc, data_dir);
    if (*feat_cmd) return runFeatures(fc, csv, data_dir);
    if (*compare_cmd) return cc.run(data_dir, std::cout);
    if (*analyze_cmd) return ac.run(std::cout);
    if (ssc.selected()) return ssc.run(std::cout);
    if (sec.selected()) return sec.run(std::cout);
    if (ssim.selected()) return ssim.run(data_dir, std::cout);
    if (*stimuli_cmd) return stic.run(data_dir, std::cout);
    if (*render_cmd) return runRender(rc, data_dir());
    if (*demo_cmd) return demo(demo_out, data_dir());
    return 0;
  }
};

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe (Mesa's software rasterizer, what OSMesa and EGL run on without a GPU) rasterizes in
  // worker threads of its own; here every renderer already runs beside the video encoder's
  // threads (and the stimulus builder runs several renderers), so they would only compete for
  // the same cores: rasterize on the rendering thread itself (docs/design.md "Threads"). Set
  // before any thread or GL context exists; a value in the environment is kept.
  setenv("LP_NUM_THREADS", "0", 0);
  CLI::App app{
      "GestureLab: expressive gesture synthesis (Hartmann, Mancini & Pelachaud) and "
      "perceptual studies"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every subcommand");
  // Global options, accepted before or after the subcommand (they fall through to the app).
  app.fallthrough();
  std::string data_option;
  const CLI::Option* data_flag = app.add_option("--data", data_option,
                                                "data directory (lexicon/, presets.xml, agents/, "
                                                "utterances/); default: $GESTURELAB_DATA, "
                                                "else next to the executable")
                                     ->type_name("DIR");
  app.add_flag_callback(
      "--version", [] { throw VersionRequested{}; },
      "print the version and the data directory in use, then exit");
  Commands commands;
  commands.add(app);
  for (CLI::App* sub : app.get_subcommands({}))
    sub->footer(
        "Global options, before or after the subcommand: --data DIR (see gesturelab --help).");
  try {
    app.parse(argc, argv);
  } catch (const VersionRequested&) {
    return printVersion(*data_flag, data_option);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return commands.run([&] { return findData(*data_flag, data_option).dir; });
  } catch (const synth::SynthError& e) {
    std::fprintf(stderr, "gesturelab: error: %s\n", e.what());
    return 1;
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "gesturelab: error: %s\n", e.what());
    return 1;
  } catch (const stimuli::StimuliError& e) {
    std::fprintf(stderr, "gesturelab: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gesturelab: error: %s\n", e.what());
    return 1;
  }
}
