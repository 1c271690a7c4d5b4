#include "study/admin_page.h"

#include <algorithm>

#include "base/html.h"

namespace gesturelab::study {

using nlohmann::json;

json progressJson(const Participants& participants, std::int64_t now_ms, std::int64_t hold_ms) {
  const std::vector<int>& list_counts = participants.listCounts();
  json ps = json::array();
  int completed = 0, ended = 0;
  std::vector<int> done_per_list(list_counts.size(), 0);
  for (const auto& [id, p] : participants.all()) {
    std::size_t answered = 0;
    std::string last;
    for (const TrialState& t : p.trials)
      if (t.response) {
        ++answered;
        last = std::max(last, t.response->answered_at);
      }
    const bool done = p.row.completed_at.has_value();
    completed += done ? 1 : 0;
    ended += p.ended ? 1 : 0;
    if (done) ++done_per_list[static_cast<std::size_t>(p.session.list)];
    ps.push_back({{"id", id},
                  {"external_id", p.row.external_id ? json(*p.row.external_id) : json(nullptr)},
                  {"list", p.session.list},
                  {"created_at", p.row.created_at},
                  {"answered", answered},
                  {"trials", p.trials.size()},
                  {"last_answer_at", last.empty() ? json(nullptr) : json(last)},
                  {"completed_at", done ? json(*p.row.completed_at) : json(nullptr)},
                  {"attention_checks", p.attention_checks},
                  {"attention_failed", p.attention_failed},
                  {"ended", p.ended ? json(*p.ended) : json(nullptr)}});
  }
  json lists = json::array();
  const std::vector<int> held = participants.heldSlots(now_ms, hold_ms);
  for (std::size_t l = 0; l < list_counts.size(); ++l)
    lists.push_back({{"list", l},
                     {"participants", list_counts[l]},
                     {"completed", done_per_list[l]},
                     {"held", held[l]}});
  return json{{"participants", ps},
              {"lists", lists},
              {"total", participants.size()},
              {"completed", completed},
              {"ended", ended}};
}

namespace {

constexpr const char* kStyle =
    "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px "
    "solid #999;padding:.2em .6em;text-align:left}";

// A string field as the page shows it: null as nothing.
std::string str(const json& v) { return v.is_null() ? std::string() : v.get<std::string>(); }

}  // namespace

std::string adminHtml(const json& pr, const std::string& token_query) {
  base::HtmlBuilder h;
  h.raw("<!doctype html>").open("html", {{"lang", "en"}}).open("head");
  h.open("meta", {{"charset", "utf-8"}}).element("title", "Study progress");
  h.open("style").raw(kStyle).close("style").close("head").open("body");
  h.element("h1", "Study progress");
  h.open("p").text(std::to_string(pr["completed"].get<int>()) + " of " +
                   std::to_string(pr["total"].get<std::size_t>()) + " participants completed, " +
                   std::to_string(pr["ended"].get<int>()) + " ended by failed attention checks. ");
  h.element("a", "CSV export (one row per response)",
            {{"href", "/admin/export.csv" + token_query}});
  h.close("p");

  h.element("h2", "Lists").open("table");
  h.row("th", {"list", "participants", "completed", "slots held"});
  for (const json& l : pr["lists"])
    h.row("td",
          {l["list"].dump(), l["participants"].dump(), l["completed"].dump(), l["held"].dump()});
  h.close("table");

  h.element("h2", "Participants").open("table");
  h.row("th", {"id", "external id", "list", "started", "answered", "last answer", "completed",
               "attention checks failed"});
  for (const json& p : pr["participants"])
    h.row("td", {str(p["id"]), str(p["external_id"]), p["list"].dump(), str(p["created_at"]),
                 p["answered"].dump() + " / " + p["trials"].dump(), str(p["last_answer_at"]),
                 str(p["completed_at"]),
                 p["attention_failed"].dump() + " / " + p["attention_checks"].dump() +
                     (p["ended"].is_null() ? "" : " (ended)")});
  h.close("table").close("body").close("html").raw("\n");
  return h.take();
}

}  // namespace gesturelab::study
