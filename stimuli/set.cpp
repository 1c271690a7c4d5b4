// Stimulus-set reader. Every check names the file and line of the element or attribute at fault
// (line numbers from pugixml's byte offsets through synth::XmlDocument).
#include "stimuli/set.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "render/encoder.h"
#include "render/limits.h"
#include "stimuli/error.h"
#include "synth/error.h"
#include "synth/xml_reader.h"

namespace gesturelab::stimuli {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kDataPrefix = "data:";

// Ids: what the manifest allows (docs/formats.md section 14): letters, digits, '_', '-', '.'.
bool validId(std::string_view id) {
  if (id.empty()) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

std::vector<std::string> splitWords(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

class Reader {
 public:
  Reader(std::string_view text, const std::string& file) : file_(file), doc_(make(text, file)) {}

  StimulusSet read() {
    const pugi::xml_node root = located([&] { return doc_->root("stimulus-set"); });
    StimulusSet set;
    set.file = file_;
    attributes(root, {"name", "version", "seed", "model"});
    set.name = text(root, "name", true);
    if (!validId(set.name)) fail(root.attribute("name"), "name '" + set.name + "' " + kIdRule);
    if (root.attribute("version")) {
      const double v = number(root.attribute("version"));
      if (v != kSetFormatVersion) {
        fail(root.attribute("version"), "version " + synth::formatNumber(v) +
                                            " is not supported (expected " +
                                            std::to_string(kSetFormatVersion) + ")");
      }
    }
    if (root.attribute("seed")) {
      const double s = number(root.attribute("seed"));
      if (s < 0 || s != static_cast<double>(static_cast<std::uint64_t>(s)))
        fail(root.attribute("seed"), "seed must be a non-negative integer");
      set.seed = static_cast<std::uint64_t>(s);
    }
    set.models = models(root);
    std::set<std::string> seen_once;
    auto once = [&](pugi::xml_node n) {
      if (!seen_once.insert(n.name()).second)
        fail(n, "<" + std::string(n.name()) + "> is given twice");
    };
    std::map<std::string, int> utterance_ids;
    forEach(root, [&](pugi::xml_node n) {
      const std::string_view name = n.name();
      if (name == "utterance") {
        attributes(n, {"file", "id"});
        UtteranceSpec u;
        u.line = line(n);
        u.file = pathRef(n, "file");
        u.id = n.attribute("id") ? text(n, "id", true)
                                 : fs::path(stripData(u.file.text)).stem().string();
        if (!validId(u.id)) fail(n, "utterance id '" + u.id + "' " + kIdRule);
        if (auto [it, fresh] = utterance_ids.emplace(u.id, u.line); !fresh) {
          fail(n, "duplicate utterance id '" + u.id + "' (first at line " +
                      std::to_string(it->second) + ")");
        }
        set.utterances.push_back(u);
      } else if (name == "agent") {
        once(n);
        attributes(n, {"file"});
        set.agent = pathRef(n, "file");
      } else if (name == "lexicon") {
        once(n);
        attributes(n, {"dir"});
        set.lexicon = pathRef(n, "dir");
      } else if (name == "presets") {
        once(n);
        attributes(n, {"file"});
        set.presets = pathRef(n, "file");
      } else if (name == "camera") {
        once(n);
        attributes(n, {"view"});
        set.camera = text(n, "view", true);
        if (set.camera != "front") {
          fail(n.attribute("view"),
               "unknown camera view '" + set.camera + "' (expected front, the renderer's camera)");
        }
      } else if (name == "video") {
        once(n);
        set.video = video(n);
      } else if (name == "neutral") {
        once(n);
        set.neutral_line = line(n);
        set.neutral = values(n, {});
      } else if (name == "single-parameter") {
        once(n);
        set.single = single(n);
      } else if (name == "combined") {
        once(n);
        set.combined = combined(n);
      } else {
        fail(n, "unknown element <" + std::string(name) +
                    "> (expected utterance, agent, lexicon, presets, camera, video, neutral, "
                    "single-parameter or combined)");
      }
    });
    if (set.utterances.empty()) fail(root, "the set has no <utterance>");
    if (!set.single && !set.combined)
      fail(root, "the set has neither <single-parameter> nor <combined>");
    if (set.single) checkUtterances(set.single->utterances, set, *set.single, "single-parameter");
    if (set.combined) checkUtterances(set.combined->utterances, set, *set.combined, "combined");
    // The directions of the single-parameter values are checked against the neutral value once
    // the agent's defaults are known (stimuli/expand.h); explicit neutral values here.
    if (set.single) {
      for (const DimensionSpec& d : set.single->dimensions) {
        const std::size_t i = dimensionIndex(d.name);
        if (!set.neutral[i]) continue;
        checkDirections(set, d, *set.neutral[i]);
      }
    }
    return set;
  }

 private:
  static constexpr const char* kIdRule = "may only have letters, digits, '_', '-' and '.'";

  static std::unique_ptr<synth::XmlDocument> make(std::string_view text, const std::string& file) {
    try {
      return std::make_unique<synth::XmlDocument>(text, file);
    } catch (const synth::SynthError& e) {
      throw StimuliError(file, e.location().line, e.message());
    }
  }

  template <typename F>
  auto located(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const synth::SynthError& e) {
      throw StimuliError(file_, e.location().line, e.message());
    }
  }

  int line(pugi::xml_node n) const { return doc_->locOf(n).line; }
  int line(pugi::xml_attribute a) const { return doc_->locOf(a).line; }
  [[noreturn]] void fail(pugi::xml_node n, const std::string& message) const {
    throw StimuliError(file_, line(n), message);
  }
  [[noreturn]] void fail(pugi::xml_attribute a, const std::string& message) const {
    throw StimuliError(file_, line(a), message);
  }

  template <typename Visit>
  void forEach(pugi::xml_node parent, Visit&& visit) {
    located([&] {
      doc_->forEachElement(parent, visit);
      return 0;
    });
  }

  void attributes(pugi::xml_node n, std::initializer_list<std::string_view> allowed) {
    for (pugi::xml_attribute a : n.attributes()) {
      if (std::find(allowed.begin(), allowed.end(), std::string_view(a.name())) == allowed.end()) {
        std::string list;
        for (std::string_view s : allowed) list += (list.empty() ? "" : ", ") + std::string(s);
        fail(a, "unknown attribute '" + std::string(a.name()) + "' on <" + n.name() +
                    "> (expected " + (list.empty() ? "none" : list) + ")");
      }
    }
  }

  std::string text(pugi::xml_node n, const char* attr, bool required) {
    const pugi::xml_attribute a = n.attribute(attr);
    if (!a) {
      if (required) fail(n, "<" + std::string(n.name()) + "> needs the attribute '" + attr + "'");
      return {};
    }
    const std::string v = a.value();
    if (required && v.empty()) fail(a, "'" + std::string(attr) + "' is empty");
    return v;
  }

  double number(pugi::xml_attribute a) {
    const std::optional<double> v = synth::parseNumber(a.value());
    if (!v) {
      fail(a, "'" + std::string(a.name()) + "' = '" + a.value() + "' is not a number");
    }
    return *v;
  }

  int integer(pugi::xml_node n, const char* attr, int lo, int hi, int fallback) {
    const pugi::xml_attribute a = n.attribute(attr);
    if (!a) return fallback;
    const double v = number(a);
    if (v != static_cast<double>(static_cast<long long>(v)) || v < lo || v > hi) {
      fail(a, "<" + std::string(n.name()) + "> " + attr + " = " + a.value() +
                  " is out of range (an integer in " + std::to_string(lo) + ".." +
                  std::to_string(hi) + ")");
    }
    return static_cast<int>(v);
  }

  static std::string stripData(const std::string& s) {
    return s.starts_with(kDataPrefix) ? s.substr(kDataPrefix.size()) : s;
  }

  PathRef pathRef(pugi::xml_node n, const char* attr) {
    PathRef r;
    r.text = text(n, attr, true);
    r.line = line(n);
    if (r.text.starts_with(kDataPrefix) && r.text.size() == kDataPrefix.size())
      fail(n.attribute(attr), "'data:' names no file");
    return r;
  }

  static std::size_t dimensionIndex(std::string_view name) {
    const auto& names = synth::Expressivity::kNames;
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  }

  void checkDimensionName(pugi::xml_node n, pugi::xml_attribute a, const std::string& name) {
    if (dimensionIndex(name) >= synth::kDimensionCount) {
      fail(a ? line(a) : line(n),
           "unknown dimension '" + name + "' (expected oac, spc, tmp, flt, pwr or rep)");
    }
  }
  [[noreturn]] void fail(int at, const std::string& message) const {
    throw StimuliError(file_, at, message);
  }

  double inRange(pugi::xml_attribute a, const std::string& dim, double v) {
    const auto [lo, hi] = synth::Expressivity::range(dim);
    if (v < lo || v > hi) {
      fail(a, dim + " = " + synth::formatNumber(v) + " is out of range [" +
                  synth::formatNumber(lo) + ", " + synth::formatNumber(hi) + "]");
    }
    return v;
  }

  // Dimension attributes (oac="..", ...) of an element that may also have `extra` attributes.
  PartialExpressivity values(pugi::xml_node n, std::initializer_list<std::string_view> extra) {
    PartialExpressivity out;
    for (pugi::xml_attribute a : n.attributes()) {
      const std::string name = a.name();
      if (std::find(extra.begin(), extra.end(), name) != extra.end()) continue;
      const std::size_t i = dimensionIndex(name);
      if (i >= synth::kDimensionCount) {
        fail(a, "unknown dimension '" + name + "' on <" + n.name() +
                    "> (expected oac, spc, tmp, flt, pwr or rep)");
      }
      out[i] = inRange(a, name, number(a));
    }
    forEach(n, [&](pugi::xml_node c) {
      fail(c, "unexpected element <" + std::string(c.name()) + "> inside <" + n.name() + ">");
    });
    return out;
  }

  VideoSpec video(pugi::xml_node n) {
    attributes(n, {"width", "height", "fps", "crf", "x264-preset", "samples"});
    VideoSpec v;
    v.line = line(n);
    v.width = integer(n, "width", render::kMinVideoSize, render::kMaxImageSize, v.width);
    v.height = integer(n, "height", render::kMinVideoSize, render::kMaxImageSize, v.height);
    for (const char* side : {"width", "height"}) {
      const int value = std::string_view(side) == "width" ? v.width : v.height;
      if (value % 2 != 0) fail(n.attribute(side), std::string("video ") + side + " must be even");
    }
    v.fps = integer(n, "fps", render::kMinVideoFps, render::kMaxVideoFps, v.fps);
    v.crf = integer(n, "crf", render::kMinCrf, render::kMaxCrf, v.crf);
    v.samples = integer(n, "samples", render::kMinSamples, 64, v.samples);
    if (n.attribute("x264-preset")) {
      v.x264_preset = text(n, "x264-preset", true);
      const auto& names = render::x264Presets();
      if (std::find(names.begin(), names.end(), v.x264_preset) == names.end()) {
        std::string list;
        for (const std::string& s : names) list += (list.empty() ? "" : ", ") + s;
        fail(n.attribute("x264-preset"),
             "unknown x264 preset '" + v.x264_preset + "' (expected " + list + ")");
      }
    }
    return v;
  }

  std::vector<std::string> utteranceList(pugi::xml_node n) {
    if (!n.attribute("utterances")) return {};
    std::vector<std::string> ids = splitWords(n.attribute("utterances").value());
    if (ids.empty()) fail(n.attribute("utterances"), "'utterances' names no utterance");
    std::set<std::string> seen;
    for (const std::string& id : ids) {
      if (!seen.insert(id).second)
        fail(n.attribute("utterances"), "utterance '" + id + "' is listed twice");
    }
    return ids;
  }

  // The `model` attribute: one or more of synth::kModelNames, space-separated, none twice.
  ModelList models(pugi::xml_node n) {
    ModelList out;
    const pugi::xml_attribute a = n.attribute("model");
    if (!a) return out;
    out.line = line(a);
    const std::vector<std::string> names = splitWords(a.value());
    if (names.empty()) fail(a, "'model' names no model (expected paper2005 and/or gesturelab)");
    for (const std::string& name : names) {
      synth::Model m{};
      try {
        m = synth::parseModel(name, "<" + std::string(n.name()) + "> model");
      } catch (const synth::SynthError& e) {
        fail(a, e.message());
      }
      if (std::find(out.models.begin(), out.models.end(), m) != out.models.end())
        fail(a, "model '" + name + "' is listed twice");
      out.models.push_back(m);
    }
    return out;
  }

  template <typename Block>
  void checkUtterances(const std::vector<std::string>& ids, const StimulusSet& set,
                       const Block& block, const char* what) const {
    for (const std::string& id : ids) {
      const bool known = std::any_of(set.utterances.begin(), set.utterances.end(),
                                     [&](const UtteranceSpec& u) { return u.id == id; });
      if (!known) {
        throw StimuliError(file_, block.line,
                           std::string("<") + what + "> names the utterance '" + id +
                               "', which the set does not have");
      }
    }
  }

  SingleParameterSpec single(pugi::xml_node n) {
    attributes(n, {"layout", "orders", "utterances", "model"});
    SingleParameterSpec s;
    s.line = line(n);
    s.utterances = utteranceList(n);
    s.models = models(n);
    if (n.attribute("layout")) {
      const std::string l = n.attribute("layout").value();
      if (l == "side_by_side") {
        s.layout = PairLayout::SideBySide;
      } else if (l == "sequential") {
        s.layout = PairLayout::Sequential;
      } else if (l == "separate") {
        s.layout = PairLayout::Separate;
      } else {
        fail(n.attribute("layout"),
             "unknown pair layout '" + l + "' (expected side_by_side, sequential or separate)");
      }
    }
    if (n.attribute("orders")) {
      const std::string o = n.attribute("orders").value();
      if (o == "both") {
        s.neutral_first = s.modified_first = true;
      } else if (o == "neutral-first") {
        s.modified_first = false;
      } else if (o == "modified-first") {
        s.neutral_first = false;
      } else {
        fail(n.attribute("orders"),
             "unknown orders '" + o + "' (expected both, neutral-first or modified-first)");
      }
    }
    std::map<std::string, int> seen;
    forEach(n, [&](pugi::xml_node c) {
      if (std::string_view(c.name()) != "dimension") {
        fail(c, "unexpected element <" + std::string(c.name()) +
                    "> inside <single-parameter> (expected dimension)");
      }
      attributes(c, {"name", "increase", "decrease"});
      DimensionSpec d;
      d.line = line(c);
      d.name = text(c, "name", true);
      checkDimensionName(c, c.attribute("name"), d.name);
      if (auto [it, fresh] = seen.emplace(d.name, d.line); !fresh) {
        fail(c, "duplicate dimension '" + d.name + "' (first at line " +
                    std::to_string(it->second) + ")");
      }
      for (const char* dir : {"increase", "decrease"}) {
        const pugi::xml_attribute a = c.attribute(dir);
        if (!a) continue;
        std::vector<double>& out = std::string_view(dir) == "increase" ? d.increase : d.decrease;
        const std::vector<std::string> words = splitWords(a.value());
        if (words.empty()) fail(a, std::string("'") + dir + "' gives no value");
        for (const std::string& w : words) {
          const std::optional<double> v = synth::parseNumber(w);
          if (!v) fail(a, std::string("'") + dir + "' value '" + w + "' is not a number");
          if (std::find(out.begin(), out.end(), *v) != out.end())
            fail(a, std::string("'") + dir + "' gives " + w + " twice");
          out.push_back(inRange(a, d.name, *v));
        }
      }
      if (d.increase.empty() && d.decrease.empty())
        fail(c, "<dimension name=\"" + d.name + "\"> needs 'increase' or 'decrease'");
      s.dimensions.push_back(d);
    });
    if (s.dimensions.empty()) fail(n, "<single-parameter> has no <dimension>");
    return s;
  }

  CombinedSpec combined(pugi::xml_node n) {
    attributes(n, {"layout", "utterances", "model"});
    CombinedSpec c;
    c.line = line(n);
    c.utterances = utteranceList(n);
    c.models = models(n);
    if (n.attribute("layout")) {
      const std::string l = n.attribute("layout").value();
      if (l == "grid") {
        c.layout = RankLayout::Grid;
      } else if (l == "sequential") {
        c.layout = RankLayout::Sequential;
      } else if (l == "separate") {
        c.layout = RankLayout::Separate;
      } else {
        fail(n.attribute("layout"),
             "unknown ranking layout '" + l + "' (expected grid, sequential or separate)");
      }
    }
    std::map<std::string, int> seen;
    bool have_orders = false;
    forEach(n, [&](pugi::xml_node e) {
      const std::string_view name = e.name();
      if (name == "intent") {
        c.intents.push_back(intent(e));
        const IntentSpec& i = c.intents.back();
        if (auto [it, fresh] = seen.emplace(i.name, i.line); !fresh) {
          fail(e, "duplicate intent '" + i.name + "' (first at line " + std::to_string(it->second) +
                      ")");
        }
      } else if (name == "orders") {
        if (have_orders) fail(e, "<orders> is given twice");
        have_orders = true;
        c.orders = orders(e);
      } else {
        fail(e, "unexpected element <" + std::string(name) +
                    "> inside <combined> (expected intent or orders)");
      }
    });
    if (c.intents.empty()) fail(n, "<combined> has no <intent>");
    return c;
  }

  IntentSpec intent(pugi::xml_node n) {
    attributes(n, {"name", "strong", "slight"});
    IntentSpec i;
    i.line = line(n);
    i.name = text(n, "name", true);
    if (!validId(i.name)) fail(n.attribute("name"), "intent name '" + i.name + "' " + kIdRule);
    for (const char* s : {"strong", "slight"}) {
      const pugi::xml_attribute a = n.attribute(s);
      if (!a) continue;
      const double v = number(a);
      if (v < 0 || v > 1) {
        fail(a, std::string(s) + " = " + a.value() + " is out of range [0, 1] (a preset strength)");
      }
      (std::string_view(s) == "strong" ? i.strong : i.slight) = v;
    }
    bool have = false;
    forEach(n, [&](pugi::xml_node c) {
      if (std::string_view(c.name()) != "inconsistent") {
        fail(c, "unexpected element <" + std::string(c.name()) +
                    "> inside <intent> (expected inconsistent)");
      }
      if (have) fail(c, "<inconsistent> is given twice");
      have = true;
      i.inconsistent_line = line(c);
      i.inconsistent = values(c, {});
      if (std::none_of(i.inconsistent.begin(), i.inconsistent.end(),
                       [](const std::optional<double>& v) { return v.has_value(); }))
        fail(c, "<inconsistent> sets no dimension");
    });
    if (!have) fail(n, "<intent name=\"" + i.name + "\"> needs an <inconsistent> setting");
    return i;
  }

  std::array<std::array<int, 4>, 4> orders(pugi::xml_node n) {
    attributes(n, {});
    std::vector<std::array<int, 4>> rows;
    forEach(n, [&](pugi::xml_node r) {
      if (std::string_view(r.name()) != "order") {
        fail(r,
             "unexpected element <" + std::string(r.name()) + "> inside <orders> (expected order)");
      }
      attributes(r, {"positions"});
      const std::vector<std::string> words = splitWords(text(r, "positions", true));
      std::array<int, 4> row{};
      bool ok = words.size() == 4;
      for (std::size_t k = 0; ok && k < 4; ++k) {
        ok = words[k].size() == 1 && words[k][0] >= '1' && words[k][0] <= '4';
        if (ok) row[k] = words[k][0] - '0';
      }
      std::array<int, 4> sorted = row;
      std::sort(sorted.begin(), sorted.end());
      if (!ok || sorted != std::array<int, 4>{1, 2, 3, 4}) {
        fail(r.attribute("positions"),
             "positions must be a permutation of 1 2 3 4 (1 neutral, 2 strong, 3 slight, "
             "4 inconsistent)");
      }
      if (rows.size() == 4) fail(r, "<orders> has more than 4 <order> rows");
      rows.push_back(row);
    });
    if (rows.size() != 4) fail(n, "<orders> needs exactly 4 <order> rows (a 4x4 Latin square)");
    for (std::size_t p = 0; p < 4; ++p) {
      std::set<int> column;
      for (const auto& r : rows) column.insert(r[p]);
      if (column.size() != 4) {
        fail(n, "the orders are not a Latin square: position " + std::to_string(p + 1) +
                    " does not show every condition once");
      }
    }
    std::array<std::array<int, 4>, 4> out{};
    std::copy(rows.begin(), rows.end(), out.begin());
    return out;
  }

  std::string file_;
  std::unique_ptr<synth::XmlDocument> doc_;
};

}  // namespace

void checkDirections(const StimulusSet& set, const DimensionSpec& d, double neutral) {
  for (double v : d.increase) {
    if (!(v > neutral)) {
      throw StimuliError(set.file, d.line,
                         "<dimension name=\"" + d.name + "\">: increase value " +
                             synth::formatNumber(v) + " is not above the neutral " + d.name + " " +
                             synth::formatNumber(neutral));
    }
  }
  for (double v : d.decrease) {
    if (!(v < neutral)) {
      throw StimuliError(set.file, d.line,
                         "<dimension name=\"" + d.name + "\">: decrease value " +
                             synth::formatNumber(v) + " is not below the neutral " + d.name + " " +
                             synth::formatNumber(neutral));
    }
  }
}

std::string_view toString(PairLayout layout) {
  switch (layout) {
    case PairLayout::SideBySide:
      return "side_by_side";
    case PairLayout::Sequential:
      return "sequential";
    case PairLayout::Separate:
      return "separate";
  }
  return "?";
}

std::string_view toString(RankLayout layout) {
  switch (layout) {
    case RankLayout::Grid:
      return "grid";
    case RankLayout::Sequential:
      return "sequential";
    case RankLayout::Separate:
      return "separate";
  }
  return "?";
}

StimulusSet parseStimulusSet(std::string_view text, const std::string& file) {
  return Reader(text, file).read();
}

StimulusSet loadStimulusSet(const std::string& path) {
  std::string text;
  try {
    text = synth::readTextFile(path, "stimulus set");
  } catch (const synth::SynthError& e) {
    throw StimuliError(path, e.message());
  }
  return parseStimulusSet(text, path);
}

std::string resolvePath(const StimulusSet& set, const PathRef& ref, const std::string& data_root) {
  if (ref.text.starts_with(kDataPrefix))
    return (fs::path(data_root) / ref.text.substr(kDataPrefix.size())).string();
  const fs::path p(ref.text);
  if (p.is_absolute()) return p.string();
  return (fs::path(set.file).parent_path() / p).string();
}

}  // namespace gesturelab::stimuli
