#include "analysis/report_html.h"

#include <algorithm>
#include <filesystem>

#include "analysis/paper_figures.h"
#include "analysis/report_markdown.h"
#include "analysis/report_text.h"
#include "base/html.h"

namespace gesturelab::analysis {
namespace {

using text::fixed;
using text::percent;
using text::percentInterval;
using text::pValue;

// Chart geometry (px) and colours, each named once.
constexpr double kChartWidth = 760, kChartHeight = 300;
constexpr double kMarginLeft = 56, kMarginRight = 16, kMarginTop = 28, kMarginBottom = 44;
constexpr const char* kBarColour = "#4a78b5";
constexpr const char* kChanceColour = "#c0392b";
constexpr std::array<const char*, kRoleCount> kRoleColours = {"#8c8c8c", "#d35400", "#f0a35e",
                                                              "#7d5ba6"};

std::string num(double v) { return fixed(v, 1); }

// An SVG chart, written with base/html.h's builder (attribute values and text escaped).
class Svg {
 public:
  Svg(const std::string& name, const std::string& title, double w, double h) {
    o_.open("svg", {{"class", "chart"},
                    {"data-chart", name},
                    {"xmlns", "http://www.w3.org/2000/svg"},
                    {"viewBox", "0 0 " + num(w) + " " + num(h)},
                    {"width", num(w)},
                    {"height", num(h)},
                    {"role", "img"},
                    {"aria-label", title}});
    o_.element("title", title);
  }
  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& tip = "") {
    o_.open("rect", {{"x", num(x)},
                     {"y", num(y)},
                     {"width", num(std::max(w, 0.0))},
                     {"height", num(std::max(h, 0.0))},
                     {"fill", fill}});
    if (!tip.empty()) o_.element("title", tip);
    o_.close("rect");
  }
  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1,
            const std::string& dash = "") {
    base::HtmlAttributes a = {{"x1", num(x1)}, {"y1", num(y1)},    {"x2", num(x2)},
                              {"y2", num(y2)}, {"stroke", stroke}, {"stroke-width", num(width)}};
    if (!dash.empty()) a.push_back({"stroke-dasharray", dash});
    o_.empty("line", a);
  }
  // Text at (x, y); `extra` are further attributes (font-size, fill, a transform).
  void text(double x, double y, const std::string& s, const std::string& anchor = "middle",
            const base::HtmlAttributes& extra = {}) {
    base::HtmlAttributes a = {{"x", num(x)}, {"y", num(y)}, {"text-anchor", anchor}};
    a.insert(a.end(), extra.begin(), extra.end());
    o_.element("text", s, a);
  }
  void diamond(double x, double y, double r, const std::string& fill, const std::string& tip) {
    o_.open("path", {{"d", "M" + num(x) + " " + num(y - r) + "L" + num(x + r) + " " + num(y) + "L" +
                               num(x) + " " + num(y + r) + "L" + num(x - r) + " " + num(y) + "Z"},
                     {"fill", fill}});
    o_.element("title", tip).close("path");
  }
  void circle(double x, double y, double r, const std::string& stroke, const std::string& tip) {
    o_.open("circle", {{"cx", num(x)},
                       {"cy", num(y)},
                       {"r", num(r)},
                       {"fill", "white"},
                       {"stroke", stroke},
                       {"stroke-width", "2"}});
    o_.element("title", tip).close("circle");
  }
  // A vertical error bar from y1 to y2 at x.
  void whisker(double x, double y1, double y2) {
    line(x, y1, x, y2, "#222", 1.5);
    line(x - 5, y1, x + 5, y1, "#222", 1.5);
    line(x - 5, y2, x + 5, y2, "#222", 1.5);
  }
  std::string done() { return o_.close("svg").take(); }

 private:
  base::HtmlBuilder o_;
};

const Expectation* expectationFor(const StudyData& data, const std::string& dimension) {
  for (const Expectation& e : data.expectations)
    if (e.dimension == dimension) return &e;
  return nullptr;
}

// Recognition per dimension with Wilson intervals, the chance line, the paper's figures and the
// simulated expectation.
std::string recognitionChart(const StudyData& data, const Analysis& a) {
  Svg s("recognition", "Recognition per dimension with 95% Wilson intervals", kChartWidth,
        kChartHeight);
  const double x0 = kMarginLeft, x1 = kChartWidth - kMarginRight;
  const double y0 = kChartHeight - kMarginBottom, y1 = kMarginTop;
  const auto y = [&](double v) { return y0 - v * (y0 - y1); };
  for (int k = 0; k <= 4; ++k) {
    const double v = k * 0.25;
    s.line(x0, y(v), x1, y(v), "#ddd");
    s.text(x0 - 6, y(v) + 4, percent(v, 0), "end");
  }
  const std::size_t n = a.recognition.size();
  const double slot = (x1 - x0) / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const RecognitionRow& r = a.recognition[i];
    const double cx = x0 + slot * (static_cast<double>(i) + 0.5);
    const double bw = slot * 0.5;
    if (!std::isnan(r.dimension_rate)) {
      s.rect(cx - bw / 2, y(r.dimension_rate), bw, y0 - y(r.dimension_rate), kBarColour,
             r.dimension + ": " + percent(r.dimension_rate) + " of " + std::to_string(r.n));
      s.whisker(cx, y(r.wilson.low), y(r.wilson.high));
    } else {
      s.text(cx, y0 - 8, "no data", "middle", {{"font-size", "11"}, {"fill", "#888"}});
    }
    if (const double paper = paperRate(r.dimension); !std::isnan(paper))
      s.diamond(cx + bw / 2 + 9, y(paper), 6, "#111", "paper §6: " + percent(paper));
    if (const Expectation* e = expectationFor(data, r.dimension))
      s.circle(cx - bw / 2 - 9, y(e->rate), 5, "#2e8b57", "expected: " + percent(e->rate));
    s.text(cx, y0 + 16, r.dimension);
  }
  s.line(x0, y(kDimensionChance), x1, y(kDimensionChance), kChanceColour, 1.5, "6 4");
  s.text(x1, y(kDimensionChance) - 5, "chance 1/6", "end",
         {{"font-size", "11"}, {"fill", kChanceColour}});
  s.line(x0, y0, x1, y0, "#333");
  // Legend.
  double lx = x0;
  s.rect(lx, 8, 12, 12, kBarColour);
  s.text(lx + 16, 18, "this study (95% Wilson)", "start", {{"font-size", "12"}});
  lx += 190;
  s.diamond(lx + 6, 14, 6, "#111", "paper");
  s.text(lx + 16, 18, "paper §6", "start", {{"font-size", "12"}});
  if (!data.expectations.empty()) {
    lx += 100;
    s.circle(lx + 6, 14, 5, "#2e8b57", "expected");
    s.text(lx + 16, 18, "simulated observer's expectation", "start", {{"font-size", "12"}});
  }
  return s.done();
}

// A colour per model: the unnamed model grey, paper2005 brown, gesturelab kBarColour's blue.
const char* modelColour(const std::optional<int>& model) {
  if (!model) return "#8c8c8c";
  return *model == kReferenceModel ? "#b5792c" : kBarColour;
}

// Recognition per dimension, one bar per model with its Wilson interval, the paper's figure as
// a diamond beside them and the chance line.
std::string recognitionModelsChart(const Analysis& a) {
  Svg s("recognition-models", "Recognition per dimension and model with 95% Wilson intervals",
        kChartWidth, kChartHeight);
  const double x0 = kMarginLeft, x1 = kChartWidth - kMarginRight;
  const double y0 = kChartHeight - kMarginBottom, y1 = kMarginTop;
  const auto y = [&](double v) { return y0 - v * (y0 - y1); };
  for (int k = 0; k <= 4; ++k) {
    const double v = k * 0.25;
    s.line(x0, y(v), x1, y(v), "#ddd");
    s.text(x0 - 6, y(v) + 4, percent(v, 0), "end");
  }
  const std::size_t n = a.recognition.size();
  const std::size_t models = a.by_model.size();
  const double slot = (x1 - x0) / static_cast<double>(n);
  const double bw = slot * 0.7 / static_cast<double>(models + 1);  // room for the diamond
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& dimension = a.recognition[i].dimension;
    const double left = x0 + slot * (static_cast<double>(i) + 0.15);
    for (std::size_t m = 0; m < models; ++m) {
      const RecognitionRow& r = a.by_model[m].tables.recognition[i];
      const double cx = left + bw * (static_cast<double>(m) + 0.5);
      const std::string name = modelName(a.by_model[m].model);
      if (std::isnan(r.dimension_rate)) {
        s.text(cx, y0 - 8, "–", "middle", {{"font-size", "11"}, {"fill", "#888"}});
        continue;
      }
      s.rect(cx - bw * 0.45, y(r.dimension_rate), bw * 0.9, y0 - y(r.dimension_rate),
             modelColour(a.by_model[m].model),
             dimension + ", " + name + ": " + percent(r.dimension_rate) + " of " +
                 std::to_string(r.n));
      s.whisker(cx, y(r.wilson.low), y(r.wilson.high));
    }
    if (const double paper = paperRate(dimension); !std::isnan(paper))
      s.diamond(left + bw * (static_cast<double>(models) + 0.5), y(paper), 6, "#111",
                "paper §6: " + percent(paper));
    s.text(x0 + slot * (static_cast<double>(i) + 0.5), y0 + 16, dimension);
  }
  s.line(x0, y(kDimensionChance), x1, y(kDimensionChance), kChanceColour, 1.5, "6 4");
  s.text(x1, y(kDimensionChance) - 5, "chance 1/6", "end",
         {{"font-size", "11"}, {"fill", kChanceColour}});
  s.line(x0, y0, x1, y0, "#333");
  double lx = x0;
  for (const ModelAnalysis& m : a.by_model) {
    s.rect(lx, 8, 12, 12, modelColour(m.model));
    s.text(lx + 16, 18, modelName(m.model), "start", {{"font-size", "12"}});
    lx += 130;
  }
  s.diamond(lx + 6, 14, 6, "#111", "paper");
  s.text(lx + 16, 18, "paper §6", "start", {{"font-size", "12"}});
  return s.done();
}

// The confusion matrix as a heat map of row percentages, each cell labelled with its count.
std::string confusionChart(const Analysis& a) {
  const double cell = 62, left = 70, top = 40;
  const double w = left + cell * kDimensionCount + 20, h = top + cell * kDimensionCount + 40;
  Svg s("confusion", "Confusion matrix: row percentages (true dimension by answer)", w, h);
  const std::vector<double> pct = rowPercentages(a.confusion);
  s.text(left + cell * kDimensionCount / 2, 14, "answered", "middle", {{"font-size", "12"}});
  for (int j = 0; j < kDimensionCount; ++j)
    s.text(left + cell * (j + 0.5), top - 8, std::string(kDimensionNames[j]));
  for (int t = 0; t < kDimensionCount; ++t) {
    s.text(left - 8, top + cell * (t + 0.5) + 4, std::string(kDimensionNames[t]), "end");
    for (int j = 0; j < kDimensionCount; ++j) {
      const double p = pct[t * kDimensionCount + j];
      const double f = std::isnan(p) ? 0 : p / 100;
      // White to kBarColour's blue by the row share.
      const int r = static_cast<int>(255 - f * (255 - 0x2c));
      const int g = static_cast<int>(255 - f * (255 - 0x5a));
      const int b = static_cast<int>(255 - f * (255 - 0xa0));
      char fill[16];
      std::snprintf(fill, sizeof fill, "#%02x%02x%02x", r, g, b);
      const std::string tip = std::string(kDimensionNames[t]) + " answered as " +
                              std::string(kDimensionNames[j]) + ": " +
                              std::to_string(a.confusion.count(t, j)) + " (" + fixed(p, 1) + "%)";
      s.rect(left + cell * j, top + cell * t, cell - 2, cell - 2, std::isnan(p) ? "#f4f4f4" : fill,
             tip);
      const std::string colour = f > 0.5 ? "white" : "#222";
      s.text(
          left + cell * (j + 0.5) - 1, top + cell * (t + 0.5) - 2,
          std::to_string(a.confusion.count(t, j)), "middle",
          t == j
              ? base::HtmlAttributes{{"font-size", "13"}, {"fill", colour}, {"font-weight", "bold"}}
              : base::HtmlAttributes{{"font-size", "13"}, {"fill", colour}});
      s.text(left + cell * (j + 0.5) - 1, top + cell * (t + 0.5) + 14,
             std::isnan(p) ? "–" : fixed(p, 0) + "%", "middle",
             {{"font-size", "10"}, {"fill", colour}});
    }
  }
  s.text(12, top + cell * kDimensionCount / 2, "true", "middle",
         {{"font-size", "12"},
          {"transform", "rotate(-90 12 " + num(top + cell * kDimensionCount / 2) + ")"}});
  return s.done();
}

// Per intent, one bar per role: `value(row)` with an optional interval, on [0, top].
template <class Value, class Low, class High, class Expected>
std::string roleChart(const std::string& name, const std::string& title, const Analysis& a,
                      double top, const std::string& axis, Value value, Low low, High high,
                      Expected expected) {
  Svg s(name, title, kChartWidth, kChartHeight);
  const double x0 = kMarginLeft, x1 = kChartWidth - kMarginRight;
  const double y0 = kChartHeight - kMarginBottom, y1 = kMarginTop;
  const auto y = [&](double v) { return y0 - v / top * (y0 - y1); };
  for (int k = 0; k <= 4; ++k) {
    const double v = top * k / 4;
    s.line(x0, y(v), x1, y(v), "#ddd");
    s.text(x0 - 6, y(v) + 4, fixed(v, top > 1 ? 1 : 2), "end");
  }
  s.text(14, (y0 + y1) / 2, axis, "middle",
         {{"font-size", "12"}, {"transform", "rotate(-90 14 " + num((y0 + y1) / 2) + ")"}});
  const double group = (x1 - x0) / kIntentCount;
  const double bw = group / (kRoleCount + 1.5);
  for (const RankingRow& r : a.ranking) {
    const double gx = x0 + group * r.intent + bw * 0.75;
    const double cx = gx + bw * (r.role + 0.5);
    const double v = value(r);
    if (!std::isnan(v)) {
      s.rect(cx - bw * 0.4, y(v), bw * 0.8, y0 - y(v), kRoleColours[r.role],
             std::string(kIntentNames[r.intent]) + ", " + std::string(kRoleNames[r.role]) + ": " +
                 fixed(v, 3));
      if (!std::isnan(low(r)) && !std::isnan(high(r))) s.whisker(cx, y(low(r)), y(high(r)));
    }
    const double e = expected(r);
    if (!std::isnan(e)) s.circle(cx, y(e), 4, "#2e8b57", "expected: " + fixed(e, 3));
    if (r.role == 0)
      s.text(x0 + group * (r.intent + 0.5), y0 + 16, std::string(kIntentNames[r.intent]));
  }
  s.line(x0, y0, x1, y0, "#333");
  for (int role = 0; role < kRoleCount; ++role) {
    const double lx = x0 + role * 120;
    s.rect(lx, 8, 12, 12, kRoleColours[role]);
    s.text(lx + 16, 18, std::string(kRoleNames[role]), "start", {{"font-size", "12"}});
  }
  return s.done();
}

double expectedRanking(const StudyData& data, const RankingRow& r, bool worth) {
  for (const RankingExpectation& e : data.ranking_expectations)
    if (e.intent == r.intent && e.role == r.role) return worth ? e.worth : e.mean_rank;
  return std::nan("");
}

constexpr const char* kStyle = R"css(
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif; color: #222;
       max-width: 1100px; margin: 2em auto; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 13px; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: right; white-space: nowrap; }
th:first-child, td:first-child { text-align: left; }
th { background: #f0f3f8; }
svg.chart { display: block; margin: 1em 0; font-size: 12px; max-width: 100%; height: auto; }
.note { color: #555; font-size: 13px; }
)css";

// A Markdown table (from report.md) as HTML: the report's tables are written once.
std::string tablesFromMarkdown(const std::string& markdown) {
  base::HtmlBuilder out;
  std::size_t pos = 0;
  bool in_table = false, header = false;
  bool in_para = false;
  while (pos < markdown.size()) {
    std::size_t end = markdown.find('\n', pos);
    if (end == std::string::npos) end = markdown.size();
    const std::string line = markdown.substr(pos, end - pos);
    pos = end + 1;
    if (line.starts_with("|")) {
      if (in_para) {
        out.close("p").raw("\n");
        in_para = false;
      }
      // Cells split on '|' not preceded by a backslash.
      std::vector<std::string> cells;
      std::string cur;
      for (std::size_t i = 1; i < line.size(); ++i) {
        if (line[i] == '|' && line[i - 1] != '\\') {
          cells.push_back(cur);
          cur.clear();
        } else if (!(line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|')) {
          cur += line[i];
        }
      }
      const auto trim = [](std::string c) {
        const std::size_t b = c.find_first_not_of(' ');
        const std::size_t e = c.find_last_not_of(' ');
        return b == std::string::npos ? std::string() : c.substr(b, e - b + 1);
      };
      if (!in_table) {
        out.open("table").raw("\n");
        in_table = true;
        header = true;
      }
      if (!cells.empty() && trim(cells[0]).starts_with("---")) continue;
      out.open("tr");
      for (const std::string& c : cells) {
        std::string t = trim(c);
        bool bold = t.starts_with("**") && t.ends_with("**") && t.size() > 4;
        if (bold) t = t.substr(2, t.size() - 4);
        const char* tag = header ? "th" : "td";
        out.open(tag);
        if (bold)
          out.element("b", t);
        else
          out.text(t);
        out.close(tag);
      }
      out.close("tr").raw("\n");
      header = false;
      continue;
    }
    if (in_table) {
      out.close("table").raw("\n");
      in_table = false;
    }
    if (line.empty()) {
      if (in_para) {
        out.close("p").raw("\n");
        in_para = false;
      }
    } else if (line.starts_with("### ")) {
      out.element("h3", line.substr(4)).raw("\n");
    } else if (line.starts_with("## ")) {
      out.element("h2", line.substr(3)).raw("\n");
    } else if (line.starts_with("# ")) {
      out.element("h1", line.substr(2)).raw("\n");
    } else {
      if (in_para)
        out.raw(" ");
      else
        out.open("p");
      in_para = true;
      out.text(line);
    }
  }
  if (in_table) out.close("table").raw("\n");
  if (in_para) out.close("p").raw("\n");
  return out.take();
}

}  // namespace

std::string htmlReport(const StudyData& data, const Analysis& a) {
  const std::string md = markdownReport(data, a);
  std::string body = tablesFromMarkdown(md);
  // The charts go after the heading of their section.
  const auto insertAfter = [&body](const std::string& heading, const std::string& content) {
    const std::size_t at = body.find(heading);
    if (at == std::string::npos) return;
    const std::size_t end = body.find('\n', at);
    body.insert(end + 1, content + "\n");
  };
  insertAfter("<h2>Single-parameter test: recognition</h2>", recognitionChart(data, a));
  insertAfter("<h3>Confusion matrix", confusionChart(a));
  if (!a.by_model.empty()) insertAfter("<h2>Recognition by model</h2>", recognitionModelsChart(a));
  const bool expected = !data.ranking_expectations.empty();
  const std::string ranks = roleChart(
      "mean-ranks", "Mean rank per role (1 = most appropriate)", a, 4.0,
      "mean rank (1 = most appropriate)", [](const RankingRow& r) { return r.mean_rank; },
      [](const RankingRow&) { return std::nan(""); },
      [](const RankingRow&) { return std::nan(""); },
      [&](const RankingRow& r) {
        return expected ? expectedRanking(data, r, false) : std::nan("");
      });
  double top = 0.5;
  for (const RankingRow& r : a.ranking)
    for (double v : {r.worth_prior, r.boot_worth_prior.high})
      if (!std::isnan(v) && v > top) top = std::min(1.0, std::ceil(v * 5) / 5);
  char npseudo[32];
  std::snprintf(npseudo, sizeof npseudo, "%g", a.options.pl_npseudo);
  const std::string estimate = a.options.pl_npseudo > 0
                                   ? std::string("pseudo-rankings, npseudo = ") + npseudo
                                   : std::string("maximum likelihood");
  const std::string worths = roleChart(
      "worths",
      "Plackett-Luce worths (" + estimate + ") per role with participant-bootstrap 95% intervals",
      a, top, "worth (" + estimate + ")", [](const RankingRow& r) { return r.worth_prior; },
      [](const RankingRow& r) { return r.boot_worth_prior.low; },
      [](const RankingRow& r) { return r.boot_worth_prior.high; },
      [&](const RankingRow& r) {
        return expected ? expectedRanking(data, r, true) : std::nan("");
      });
  insertAfter("<h2>Combined test: rankings</h2>", ranks + "\n" + worths);
  const std::string title =
      "GestureLab analysis of " + std::filesystem::path(data.path).filename().string();
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta "
         "name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         base::htmlEscape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n" +
         body +
         "<p class=\"note\">Circles: the simulated observer's expectation (when the database came "
         "from <code>gesturelab study simulate</code>); diamonds: the paper's published figures "
         "(§6).</p>\n</body>\n</html>\n";
}

}  // namespace gesturelab::analysis
