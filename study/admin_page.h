// The admin pages' content (docs/study-runner.md, "Admin"): the progress of every participant
// and list as JSON (GET /admin/progress) and the same as an HTML page (GET /admin), built with
// base/html.h's HtmlBuilder. Pure: the server calls them under its lock.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "study/participants.h"

namespace gesturelab::study {

// Per participant the ids, list, answers, completion, attention checks and end; per list its
// participants, completions and the slots held at `now_ms` (Participants::heldSlots with
// `hold_ms`); the totals.
nlohmann::json progressJson(const Participants& participants, std::int64_t now_ms,
                            std::int64_t hold_ms);

// The progress page of `progress` (progressJson's). `token_query` is appended to the CSV
// export's link: "?token=T" (percent-encoded) when the page was asked for with one, else empty.
std::string adminHtml(const nlohmann::json& progress, const std::string& token_query);

}  // namespace gesturelab::study
