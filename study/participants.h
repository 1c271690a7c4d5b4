// The participants' progress as the server keeps it in memory, and its recovery from the study
// database's rows (docs/study-runner.md, "Durability and group commit"): pure, with no HTTP and
// no SQL. The server reads the rows (study/runner_db.h) and holds one Participants under its
// lock; nothing here is thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "base/iso_time.h"
#include "study/runner_db.h"
#include "study/store.h"

namespace gesturelab::study {

// One trial of a participant: its row, which clips have ended once, and its answer.
struct TrialState {
  TrialRow row;
  std::vector<bool> ended;                // per clip position
  std::int64_t plays = 0;                 // `play` events before the answer
  std::optional<std::int64_t> opened_ms;  // when every clip had ended once
  std::optional<ResponseRow> response;
};

struct Participant {
  ParticipantRow row;
  SessionRow session;
  std::vector<TrialState> trials;
  bool questionnaire = false;
  int attention_checks = 0, attention_failed = 0;  // answered, failed
  std::optional<std::string> ended;                // why the session ended early
  std::int64_t last_activity_ms = 0;               // the session, an event or an answer

  // The first unanswered trial (trials.size() when every trial is answered).
  std::size_t current() const;
};

// Every row the recovery reads, as study::RunnerDb returns them (trials and responses ordered
// by participant and index, events in insertion order).
struct RecoveryRows {
  std::vector<ParticipantRow> participants;
  std::vector<SessionRow> sessions;
  std::vector<TrialRow> trials;
  std::vector<ResponseRow> responses;
  std::vector<EventRow> events;
  std::set<std::string> questionnaire;  // the participants who answered it
};

// What ends a session early (the study definition's attention checks).
struct AttentionRule {
  int checks = 0;        // attention checks per participant; 0: sessions never end early
  int max_failures = 0;  // failed checks that end a session
};

// An event's effect on its trial: a `play` counts, an `ended` marks its clip, and the trial opens
// for an answer at the event that ends its last clip. Events outside the trial change nothing.
void applyEvent(TrialState& trial, const EventRow& event);

class Participants {
 public:
  explicit Participants(int lists);

  // Rebuilds every participant from the database's rows. A participant without a session row
  // (a crash between the two commits of a new session) holds no token, counts for no list and is
  // left out; a session ends early when its failed checks reach the rule's limit and it has not
  // completed (derived from the responses, so a crash between a response and its session_ends
  // row changes nothing).
  void recover(RecoveryRows rows, const AttentionRule& rule);

  // The participant whose session token has this SHA-256, or null.
  Participant* byToken(const std::string& token_sha256);
  bool contains(const std::string& id) const { return by_id_.count(id) != 0; }
  // A new participant: registers its token and counts it for its list.
  void add(Participant p);

  // How many list slots each list holds at `now_ms`: its completed sessions and its unfinished
  // ones whose last activity is younger than `hold_ms` (an ended session holds none).
  std::vector<int> heldSlots(std::int64_t now_ms, std::int64_t hold_ms) const;

  const std::map<std::string, Participant>& all() const { return by_id_; }  // by id
  const std::vector<int>& listCounts() const { return list_counts_; }       // sessions per list
  std::size_t size() const { return by_id_.size(); }

 private:
  std::map<std::string, Participant> by_id_;
  std::map<std::string, std::string> by_token_;  // token SHA-256 -> participant id
  std::vector<int> list_counts_;
};

// The runner's ISO 8601 times (base/iso_time.h).
using base::isoMs;
using base::parseIsoMs;

}  // namespace gesturelab::study
