// The participants' state rebuilt from database rows (study/participants.h), without a database
// or a server: who is left out, what a trial's events and answers make of it, when a session has
// ended, which list slots are held, and the ISO times the rows carry.
#include "study/participants.h"

#include <gtest/gtest.h>

namespace gesturelab::study {
namespace {

SessionRow session(const std::string& id, std::int64_t list, const std::string& created) {
  SessionRow s;
  s.token_sha256 = "sha-" + id;
  s.participant_id = id;
  s.list = list;
  s.created_at = created;
  return s;
}

ParticipantRow participant(const std::string& id) {
  ParticipantRow p;
  p.id = id;
  p.external_id = "ext-" + id;
  p.created_at = "2026-01-01T00:00:00.000Z";
  return p;
}

TrialRow trial(const std::string& id, std::int64_t idx, const std::string& kind, int clips) {
  TrialRow t;
  t.participant_id = id;
  t.idx = idx;
  t.kind = kind;
  for (int k = 0; k < clips; ++k) t.stimulus_ids.push_back("c" + std::to_string(k));
  if (kind == "attention") {
    t.correct_dimension = "spc";
    t.correct_direction = "increase";
  }
  return t;
}

ResponseRow response(const std::string& id, std::int64_t idx, const std::string& at,
                     std::optional<bool> passed = std::nullopt) {
  ResponseRow r;
  r.participant_id = id;
  r.trial_idx = idx;
  r.answered_at = at;
  r.attention_passed = passed;
  return r;
}

EventRow event(const std::string& id, std::int64_t idx, std::int64_t pos, const std::string& type,
               std::int64_t ms) {
  EventRow e;
  e.participant_id = id;
  e.trial_idx = idx;
  e.position = pos;
  e.type = type;
  e.received_ms = ms;
  return e;
}

constexpr std::int64_t kT0 = 1767225600000;  // 2026-01-01T00:00:00.000Z

TEST(ParticipantsTest, AParticipantWithoutASessionRowIsLeftOut) {
  RecoveryRows rows;
  rows.participants = {participant("a"), participant("orphan")};
  rows.sessions = {session("a", 1, "2026-01-01T00:00:00.000Z")};
  rows.trials = {trial("a", 0, "forced_choice", 2), trial("orphan", 0, "forced_choice", 2)};
  rows.responses = {response("orphan", 0, "2026-01-01T00:01:00.000Z")};
  rows.events = {event("orphan", 0, 0, "ended", kT0)};
  rows.questionnaire = {"orphan"};
  Participants ps(2);
  ps.recover(std::move(rows), AttentionRule{});
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_FALSE(ps.contains("orphan"));
  EXPECT_EQ(ps.listCounts(), (std::vector<int>{0, 1}));
  Participant* a = ps.byToken("sha-a");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->row.external_id, "ext-a");
  EXPECT_EQ(a->trials.size(), 1u);
  EXPECT_EQ(ps.byToken("sha-orphan"), nullptr);
}

TEST(ParticipantsTest, EventsOpenATrialAtItsLastClipsFirstEnd) {
  RecoveryRows rows;
  rows.participants = {participant("a")};
  rows.sessions = {session("a", 0, "2026-01-01T00:00:00.000Z")};
  rows.trials = {trial("a", 0, "forced_choice", 2), trial("a", 1, "ranking", 4)};
  rows.events = {event("a", 0, 0, "play", kT0 + 10),  event("a", 0, 0, "ended", kT0 + 20),
                 event("a", 0, 0, "play", kT0 + 30),  event("a", 0, 0, "ended", kT0 + 40),
                 event("a", 0, 7, "ended", kT0 + 45),  // no such position: ignored
                 event("a", 9, 0, "ended", kT0 + 46),  // no such trial: only the activity
                 event("a", 0, 1, "ended", kT0 + 50), event("a", 0, 1, "ended", kT0 + 60)};
  Participants ps(1);
  ps.recover(std::move(rows), AttentionRule{});
  const Participant& a = ps.all().at("a");
  const TrialState& t = a.trials[0];
  EXPECT_EQ(t.plays, 2);
  EXPECT_EQ(t.ended, (std::vector<bool>{true, true}));
  EXPECT_EQ(t.opened_ms, kT0 + 50);  // not the repeated end at +60
  EXPECT_FALSE(a.trials[1].opened_ms);
  EXPECT_EQ(a.last_activity_ms, kT0 + 60);
  EXPECT_EQ(a.current(), 0u);
}

TEST(ParticipantsTest, AnswersMoveTheCurrentTrialAndCountAttentionChecks) {
  RecoveryRows rows;
  rows.participants = {participant("a")};
  rows.sessions = {session("a", 0, "2026-01-01T00:00:00.000Z")};
  rows.trials = {trial("a", 0, "attention", 2), trial("a", 1, "forced_choice", 2),
                 trial("a", 2, "attention", 2)};
  rows.responses = {response("a", 0, "2026-01-01T00:00:05.000Z", true),
                    response("a", 1, "2026-01-01T00:00:09.000Z"),
                    response("a", 7, "2026-01-01T00:09:00.000Z")};  // beyond the trials
  rows.questionnaire = {"a"};
  Participants ps(1);
  ps.recover(std::move(rows), AttentionRule{2, 1});
  const Participant& a = ps.all().at("a");
  EXPECT_EQ(a.current(), 2u);
  EXPECT_EQ(a.attention_checks, 1);
  EXPECT_EQ(a.attention_failed, 0);
  EXPECT_FALSE(a.ended);
  EXPECT_TRUE(a.questionnaire);
  EXPECT_EQ(a.last_activity_ms, kT0 + 9000);
}

TEST(ParticipantsTest, ASessionEndsWhenItsFailuresReachTheLimitUnlessItCompleted) {
  const auto rowsWith = [](bool completed) {
    RecoveryRows rows;
    rows.participants = {participant("a")};
    if (completed) rows.participants[0].completed_at = "2026-01-01T00:01:00.000Z";
    rows.sessions = {session("a", 0, "2026-01-01T00:00:00.000Z")};
    rows.trials = {trial("a", 0, "attention", 2), trial("a", 1, "attention", 2)};
    rows.responses = {response("a", 0, "2026-01-01T00:00:05.000Z", false)};
    return rows;
  };
  Participants two(1);
  two.recover(rowsWith(false), AttentionRule{2, 2});
  EXPECT_FALSE(two.all().at("a").ended);  // one failure of two allowed
  Participants one(1);
  one.recover(rowsWith(false), AttentionRule{2, 1});
  EXPECT_EQ(one.all().at("a").ended, "attention_failed");
  EXPECT_EQ(one.all().at("a").attention_failed, 1);
  Participants done(1);
  done.recover(rowsWith(true), AttentionRule{2, 1});
  EXPECT_FALSE(done.all().at("a").ended);
  Participants none(1);
  none.recover(rowsWith(false), AttentionRule{0, 1});  // a study without checks never ends early
  EXPECT_FALSE(none.all().at("a").ended);
}

TEST(ParticipantsTest, HeldSlotsCountCompletedAndRecentSessionsButNotEndedOnes) {
  const std::int64_t hold = 60 * 60000;
  Participants ps(3);
  const auto add = [&](const std::string& id, int list, std::int64_t last, bool completed,
                       bool ended) {
    Participant p;
    p.row.id = id;
    if (completed) p.row.completed_at = "2026-01-01T00:00:00.000Z";
    if (ended) p.ended = "attention_failed";
    p.session.token_sha256 = "sha-" + id;
    p.session.list = list;
    p.last_activity_ms = last;
    ps.add(std::move(p));
  };
  add("recent", 0, kT0 - hold + 1, false, false);
  add("stale", 0, kT0 - hold, false, false);
  add("completed-long-ago", 1, kT0 - 10 * hold, true, false);
  add("ended", 2, kT0, false, true);
  EXPECT_EQ(ps.heldSlots(kT0, hold), (std::vector<int>{1, 1, 0}));
  EXPECT_EQ(ps.listCounts(), (std::vector<int>{2, 1, 1}));
  ASSERT_NE(ps.byToken("sha-stale"), nullptr);
  EXPECT_EQ(ps.byToken("sha-stale")->row.id, "stale");
}

}  // namespace
}  // namespace gesturelab::study
