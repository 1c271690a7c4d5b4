#include "study/participants.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "study/randomise.h"

namespace gesturelab::study {

std::size_t Participant::current() const {
  std::size_t i = 0;
  while (i < trials.size() && trials[i].response) ++i;
  return i;
}

void applyEvent(TrialState& t, const EventRow& e) {
  if (e.position < 0 || e.position >= static_cast<std::int64_t>(t.ended.size())) return;
  if (e.type == "play") ++t.plays;
  if (e.type == "ended") {
    t.ended[static_cast<std::size_t>(e.position)] = true;
    if (!t.opened_ms && std::all_of(t.ended.begin(), t.ended.end(), [](bool b) { return b; }))
      t.opened_ms = e.received_ms;
  }
}

Participants::Participants(int lists) : list_counts_(static_cast<std::size_t>(lists), 0) {}

void Participants::recover(RecoveryRows rows, const AttentionRule& rule) {
  std::map<std::string, ParticipantRow> prows;
  for (ParticipantRow& p : rows.participants) prows[p.id] = std::move(p);
  for (SessionRow& s : rows.sessions) {
    Participant& p = by_id_[s.participant_id];
    p.row = prows[s.participant_id];
    by_token_[s.token_sha256] = s.participant_id;
    if (s.list >= 0 && s.list < static_cast<std::int64_t>(list_counts_.size()))
      ++list_counts_[static_cast<std::size_t>(s.list)];
    p.last_activity_ms = parseIsoMs(s.created_at).value_or(0);
    p.session = std::move(s);
  }
  for (TrialRow& t : rows.trials) {
    const auto it = by_id_.find(t.participant_id);
    if (it == by_id_.end()) continue;
    TrialState ts;
    ts.ended.assign(t.stimulus_ids.size(), false);
    ts.row = std::move(t);
    it->second.trials.push_back(std::move(ts));
  }
  for (ResponseRow& r : rows.responses) {
    const auto it = by_id_.find(r.participant_id);
    if (it == by_id_.end() || r.trial_idx >= static_cast<std::int64_t>(it->second.trials.size()))
      continue;
    Participant& p = it->second;
    TrialState& t = p.trials[static_cast<std::size_t>(r.trial_idx)];
    if (t.row.kind == "attention") {
      ++p.attention_checks;
      if (r.attention_passed == false) ++p.attention_failed;
    }
    p.last_activity_ms = std::max(p.last_activity_ms, parseIsoMs(r.answered_at).value_or(0));
    t.response = std::move(r);
  }
  for (auto& [id, p] : by_id_)
    if (rule.checks > 0 && p.attention_failed >= rule.max_failures && !p.row.completed_at)
      p.ended = "attention_failed";
  for (const EventRow& e : rows.events) {
    const auto it = by_id_.find(e.participant_id);
    if (it == by_id_.end()) continue;
    it->second.last_activity_ms = std::max(it->second.last_activity_ms, e.received_ms);
    if (e.trial_idx < 0 || e.trial_idx >= static_cast<std::int64_t>(it->second.trials.size()))
      continue;
    applyEvent(it->second.trials[static_cast<std::size_t>(e.trial_idx)], e);
  }
  for (const std::string& id : rows.questionnaire) {
    const auto it = by_id_.find(id);
    if (it != by_id_.end()) it->second.questionnaire = true;
  }
}

Participant* Participants::byToken(const std::string& token_sha256) {
  const auto it = by_token_.find(token_sha256);
  return it == by_token_.end() ? nullptr : &by_id_.at(it->second);
}

void Participants::add(Participant p) {
  by_token_[p.session.token_sha256] = p.row.id;
  ++list_counts_[static_cast<std::size_t>(p.session.list)];
  const std::string id = p.row.id;
  by_id_[id] = std::move(p);
}

std::vector<int> Participants::heldSlots(std::int64_t now_ms, std::int64_t hold_ms) const {
  std::vector<int> held(list_counts_.size(), 0);
  for (const auto& [id, p] : by_id_) {
    const auto l = static_cast<std::size_t>(p.session.list);
    if (l >= held.size()) continue;
    if (holdsSlot(p.row.completed_at.has_value(), p.ended.has_value(), now_ms, p.last_activity_ms,
                  hold_ms))
      ++held[l];
  }
  return held;
}

}  // namespace gesturelab::study
