// The admin pages' content (study/admin_page.h) from a participants' state: the counts per list
// and in total, and the HTML page with every value escaped and the token kept in the CSV link.
#include "study/admin_page.h"

#include <gtest/gtest.h>

namespace gesturelab::study {
namespace {

using nlohmann::json;

constexpr std::int64_t kT0 = 1767225600000;  // 2026-01-01T00:00:00.000Z
constexpr std::int64_t kHold = 60 * 60000;

Participants sample() {
  Participants ps(2);
  Participant a;
  a.row.id = "p-a";
  a.row.external_id = "<script>x</script>";
  a.row.created_at = "2026-01-01T00:00:00.000Z";
  a.row.completed_at = "2026-01-01T00:05:00.000Z";
  a.session.token_sha256 = "sha-a";
  a.session.list = 1;
  for (int k = 0; k < 2; ++k) {
    TrialState t;
    ResponseRow r;
    r.answered_at = k == 0 ? "2026-01-01T00:04:00.000Z" : "2026-01-01T00:05:00.000Z";
    t.response = r;
    a.trials.push_back(t);
  }
  a.attention_checks = 1;
  ps.add(a);
  Participant b;
  b.row.id = "p-b";
  b.row.created_at = "2026-01-01T00:01:00.000Z";
  b.session.token_sha256 = "sha-b";
  b.session.list = 0;
  b.trials.resize(3);
  b.attention_checks = 2;
  b.attention_failed = 2;
  b.ended = "attention_failed";
  b.last_activity_ms = kT0;
  ps.add(b);
  return ps;
}

TEST(AdminPageTest, ProgressCountsParticipantsListsAndHeldSlots) {
  const json pr = progressJson(sample(), kT0, kHold);
  EXPECT_EQ(pr["total"], 2);
  EXPECT_EQ(pr["completed"], 1);
  EXPECT_EQ(pr["ended"], 1);
  EXPECT_EQ(pr["lists"], json::parse(R"([{"list":0,"participants":1,"completed":0,"held":0},
                                         {"list":1,"participants":1,"completed":1,"held":1}])"));
  const json& a = pr["participants"][0];
  EXPECT_EQ(a["id"], "p-a");
  EXPECT_EQ(a["answered"], 2);
  EXPECT_EQ(a["last_answer_at"], "2026-01-01T00:05:00.000Z");
  EXPECT_EQ(a["completed_at"], "2026-01-01T00:05:00.000Z");
  EXPECT_TRUE(a["ended"].is_null());
  const json& b = pr["participants"][1];
  EXPECT_TRUE(b["external_id"].is_null());
  EXPECT_TRUE(b["last_answer_at"].is_null());
  EXPECT_EQ(b["ended"], "attention_failed");
}

TEST(AdminPageTest, ThePageEscapesEveryValueAndKeepsTheTokenInTheExportLink) {
  const std::string html = adminHtml(progressJson(sample(), kT0, kHold), "?token=a%20b");
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("<td>&lt;script&gt;x&lt;/script&gt;</td>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"/admin/export.csv?token=a%20b\">CSV export"), std::string::npos);
  EXPECT_NE(html.find("<p>1 of 2 participants completed, 1 ended by failed attention checks. "),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>1</td><td>1</td><td>1</td><td>1</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<td>2 / 2 (ended)</td></tr>"), std::string::npos);
  EXPECT_NE(html.find("<td>0 / 1</td></tr>"), std::string::npos);
  EXPECT_TRUE(html.starts_with("<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\">"));
  EXPECT_TRUE(html.ends_with("</table></body></html>\n"));
  EXPECT_NE(adminHtml(progressJson(sample(), kT0, kHold), "").find("href=\"/admin/export.csv\""),
            std::string::npos);
}

}  // namespace
}  // namespace gesturelab::study
