// The study server's rooms, wired together: the route table with its thin handlers, the
// participants' state (study/participants.h) under one lock, the group commit
// (study/commit_queue.h), the files (study/media.h), the API's bodies (study/api_bodies.h), the
// admin pages (study/admin_page.h), the rate limit and tokens (study/access.h). The signal pipe
// is study/run_until_signal.cpp.
#include "study/server.h"

#include <httplib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>

#include "study/access.h"
#include "study/admin_page.h"
#include "study/api_bodies.h"
#include "study/commit_queue.h"
#include "study/definition.h"
#include "study/error.h"
#include "study/http_reply.h"
#include "study/manifest.h"
#include "study/media.h"
#include "study/participants.h"
#include "study/randomise.h"
#include "study/runner_db.h"
#include "study/store.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Request = httplib::Request;
using Response = httplib::Response;

constexpr std::array<const char*, 6> kDims = {"oac", "spc", "tmp", "flt", "pwr", "rep"};

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool contains(std::initializer_list<const char*> set, const std::string& v) {
  return std::any_of(set.begin(), set.end(), [&](const char* s) { return v == s; });
}
template <std::size_t N>
bool contains(const std::array<const char*, N>& set, const std::string& v) {
  return std::any_of(set.begin(), set.end(), [&](const char* s) { return v == s; });
}

// Printable text of at most `max` bytes, no control characters (UTF-8 passes through).
bool plainText(const std::string& v, std::size_t max) {
  if (v.size() > max) return false;
  return std::none_of(v.begin(), v.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f;
  });
}

// The answer sets of the questionnaire (docs/study-runner.md, "POST /api/questionnaire").
struct Question {
  const char* key;
  std::vector<std::string> answers;
};
const std::vector<Question>& questions() {
  static const std::vector<Question> kQuestions = {
      {"age_range", {"18-24", "25-34", "35-44", "45-54", "55-64", "65+", "no_answer"}},
      {"gender", {"woman", "man", "non_binary", "self_described", "no_answer"}},
      {"agent_experience", {"none", "some", "regular", "expert", "no_answer"}}};
  return kQuestions;
}

}  // namespace

struct StudyServer::Impl {
  ServerOptions opt;
  StudyDefinition def;
  StimulusSet set;
  StudyDesign design;
  std::string web_dir;      // canonical, or empty
  nlohmann::json texts_en;  // the page's English texts with the definition's, or null
  std::string admin_token;
  std::string admin_sha;

  std::mutex db_mu;  // guards both database connections
  std::optional<Store> store;
  std::optional<RunnerDb> rdb;

  std::mutex mu;  // guards the participants
  Participants participants;
  ApiBodies bodies{def, set, design, texts_en};
  RateLimiter limiter;
  std::optional<CommitQueue> commits;  // started last

  std::mutex log_mu;
  httplib::Server http;
  int port = 0;
  int listen_fd = -1;  // the listening socket (owned by http), seen in its socket options

  explicit Impl(ServerOptions o)
      : opt(std::move(o)),
        def(loadDefinition()),
        set(loadStimulusSet(def.stimuli_dir.empty() ? opt.stimuli_dir : def.stimuli_dir)),
        design(designFromDefinition(set, def)),
        web_dir(canonicalWebDir()),
        texts_en(loadEnglishTexts(web_dir, def)),
        admin_token(opt.admin_token.empty() ? randomHex(16) : opt.admin_token),
        admin_sha(sha256Hex(admin_token)),
        participants(design.lists),
        limiter(opt.rate_limit) {
    openDatabase();
    configureHttp();
    routes();
    port = opt.port == 0 ? http.bind_to_any_port(opt.host)
                         : (http.bind_to_port(opt.host, opt.port) ? opt.port : -1);
    if (port < 0)
      throw StudyError(opt.host + ":" + std::to_string(opt.port), "cannot bind the address");
    // httplib listens with a backlog of 5: under a burst of new connections (200 participants,
    // or keep-alive connections closed and reopened) the kernel then drops SYNs and the client
    // retries after 1 s, which is most of the latency tail. Calling listen() again on the
    // listening socket sets its backlog (Linux; capped by net.core.somaxconn).
    if (listen_fd >= 0 && ::listen(listen_fd, kListenBacklog) != 0)
      throw StudyError(opt.host + ":" + std::to_string(port),
                       std::string("cannot listen: ") + std::strerror(errno));
    // Started last: a constructor that throws must not leave a joinable thread behind.
    commits.emplace([this](const CommitQueue::Writes& w) { commit(w); });
  }
  // The committer first: it commits what is pending while both connections are still open.
  ~Impl() { commits.reset(); }

  // The definition: the file's, or the default study of the options. Command-line settings
  // that a definition also makes are refused rather than silently overridden.
  StudyDefinition loadDefinition() const {
    if (opt.study_file.empty()) {
      checkStudySet("", "", opt.stimuli_dir);
      return defaultDefinition(opt.lists, opt.completion_code, opt.redirect);
    }
    StudyDefinition d = readDefinition(opt.study_file);
    const std::string why = "the study definition " + opt.study_file + " sets this; ";
    if (opt.lists != 1) throw StudyError("--lists", why + "change <forced-choice lists> there");
    if (!opt.completion_code.empty())
      throw StudyError("--completion-code", why + "change <completion code> there");
    if (opt.redirect != kDefaultRedirect)
      throw StudyError("--redirect", why + "change <completion redirect> there");
    checkStudySet(opt.study_file, d.stimuli_dir, opt.stimuli_dir);
    return d;
  }

  std::string canonicalWebDir() const {
    if (opt.web_dir.empty()) return "";
    std::error_code ec;
    const std::string dir = fs::canonical(opt.web_dir, ec).string();
    if (ec || !fs::is_regular_file(fs::path(dir) / "index.html"))
      throw StudyError(opt.web_dir, "not a directory of participant pages (no index.html)");
    return dir;
  }

  std::int64_t clockMs() const { return opt.clock ? opt.clock() : nowMs(); }
  std::int64_t slotHoldMs() const {
    return static_cast<std::int64_t>(def.slot_hold_minutes * 60000.0);
  }

  void openDatabase() {
    std::error_code ec;
    store.emplace(fs::exists(opt.db_path, ec) ? Store::open(opt.db_path)
                                              : Store::create(opt.db_path));
    rdb.emplace(RunnerDb::open(opt.db_path));
    checkDefinition();
    // The stimuli table lists the set's entries; the trials must refer only to them.
    const std::set<std::string> known = rdb->stimulusIds();
    for (const TrialRow& t : rdb->trials())
      for (const std::string& id : t.stimulus_ids)
        if (set.by_id.count(id) == 0)
          throw StudyError(opt.db_path, "trial " + std::to_string(t.idx) + " of participant '" +
                                            t.participant_id + "' shows '" + id +
                                            "', which the stimulus set " + set.dir + " lacks");
    store->transaction([&] {
      for (const SetEntry& e : set.entries) {
        // A row of a database upgraded from version 1 gets its model now.
        if (known.count(e.id) != 0) {
          store->setStimulusModel(e.id, e.model);
          continue;
        }
        store->addStimulus(stimulusRow(e));
      }
    });
    // The participants' progress, rebuilt from the database.
    RecoveryRows rows;
    rows.participants = rdb->participants();
    rows.sessions = rdb->sessions();
    rows.trials = rdb->trials();
    rows.responses = rdb->responses();
    rows.events = rdb->events();
    rows.questionnaire = rdb->questionnaireParticipants();
    participants.recover(std::move(rows),
                         AttentionRule{design.attention_checks, def.max_attention_failures});
  }

  // One definition per database: its SHA-256 is recorded when the database is first served.
  void checkDefinition() {
    const std::string sha = sha256Hex(def.canonicalJson());
    const std::optional<std::string> recorded = rdb->info("definition_sha256");
    if (recorded && *recorded != sha)
      throw StudyError(opt.db_path,
                       "was served with another study definition ('" +
                           rdb->info("definition_name").value_or("?") + "', SHA-256 " +
                           recorded->substr(0, 12) + "...) than this one ('" + def.name +
                           "', SHA-256 " + sha.substr(0, 12) +
                           "...); serve it with the same definition and options, or start a "
                           "new database");
    if (!recorded) {
      rdb->transaction([&] {
        rdb->setInfo("definition_sha256", sha);
        rdb->setInfo("definition_name", def.name);
        rdb->setInfo("definition", def.canonicalJson());
      });
    }
  }

  // The commit queue's batch: one transaction per connection, Store's first.
  void commit(const CommitQueue::Writes& w) {
    std::lock_guard<std::mutex> db_lock(db_mu);
    if (!w.store_ops.empty())
      store->transaction([&] {
        for (const auto& op : w.store_ops) op();
      });
    if (!w.rdb_ops.empty())
      rdb->transaction([&] {
        for (const auto& op : w.rdb_ops) op();
      });
  }

  // ------------------------------------------------------------------ the shared openings

  // What a write handler leaves for after the lock: its batch, and the reply once committed.
  struct Pending {
    std::shared_ptr<CommitQueue::Batch> batch;
    int status = 200;
    json body;
  };

  // Waits (without mu) until the batch committed, then replies; a failed batch is a 500.
  void replyWhenCommitted(const Pending& w, Response& res) {
    const std::string error = commits->wait(w.batch);
    if (!error.empty())
      return sendError(res, 500, "internal", "the database refused the write: " + error);
    sendJson(res, w.status, w.body);
  }

  // Refuses writes after a failed commit (caller sends nothing else).
  bool writable(Response& res) {
    if (!commits->broken()) return true;
    sendError(res, 500, "internal", "a database write failed earlier; restart the server");
    return false;
  }

  // The participant whose session token the request carries (Authorization: Bearer), or null
  // after sending 401. Caller holds mu.
  Participant* participantOf(const Request& req, Response& res) {
    const std::optional<std::string> token = bearerToken(req.get_header_value("Authorization"));
    if (!token) {
      sendError(res, 401, "no_session", "send the session token as 'Authorization: Bearer TOKEN'");
      return nullptr;
    }
    Participant* p = participants.byToken(sha256Hex(*token));
    if (p == nullptr) sendError(res, 401, "unknown_session", "no session has this token");
    return p;
  }

  // The trial named by body["trial"], which must be the participant's current, unanswered one;
  // sends the error otherwise. Caller holds mu.
  TrialState* currentTrial(Participant& p, const json& b, Response& res) {
    if (!b.contains("trial") || !b["trial"].is_number_integer())
      return sendError(res, 400, "bad_field", "trial: missing or not an integer"), nullptr;
    const auto idx = b["trial"].get<std::int64_t>();
    if (idx < 0 || idx >= static_cast<std::int64_t>(p.trials.size()))
      return sendError(res, 400, "out_of_range",
                       "trial: " + std::to_string(idx) + " is outside 0.." +
                           std::to_string(p.trials.size() - 1)),
             nullptr;
    TrialState& t = p.trials[static_cast<std::size_t>(idx)];
    if (t.response)
      return sendJson(
                 res, 409,
                 json{{"error", "already_answered"},
                      {"message", "this trial's answer is recorded already; it was not changed"},
                      {"answer", ApiBodies::answer(*t.response)}}),
             nullptr;
    if (p.ended)
      return sendJson(res, 409,
                      json{{"error", "session_ended"},
                           {"message", "this session has ended (" + *p.ended + ")"},
                           {"next", bodies.done(p)}}),
             nullptr;
    if (static_cast<std::size_t>(idx) != p.current())
      return sendError(res, 409, "not_current_trial",
                       "trial " + std::to_string(idx) + " is not the current trial (" +
                           std::to_string(p.current()) + ")"),
             nullptr;
    return &t;
  }

  // The opening every participant's write shares: the body parsed (400 malformed_json), the
  // session (401), the server writable (500); then `handle` under mu. What it returns is
  // replied after its batch committed, without mu; nullopt when it has replied itself.
  using ParticipantWrite = std::function<std::optional<Pending>(Participant&, const json&)>;
  void withParticipant(const Request& req, Response& res, const ParticipantWrite& handle) {
    json b = json::parse(req.body, nullptr, false);
    const bool object = !b.is_discarded() && b.is_object();
    if (!object) sendError(res, 400, "malformed_json", "the body must be one JSON object");
    std::unique_lock<std::mutex> lock(mu);
    Participant* p = participantOf(req, res);
    if (p == nullptr || !object || !writable(res)) return;
    const std::optional<Pending> w = handle(*p, b);
    lock.unlock();
    if (w) replyWhenCommitted(*w, res);
  }

  // withParticipant, and then the trial the body names, which must be the current one (400,
  // 409 already_answered, session_ended or not_current_trial).
  using TrialWrite = std::function<std::optional<Pending>(Participant&, TrialState&, const json&)>;
  void withCurrentTrial(const Request& req, Response& res, const TrialWrite& handle) {
    withParticipant(req, res, [&](Participant& p, const json& b) -> std::optional<Pending> {
      TrialState* t = currentTrial(p, b, res);
      if (t == nullptr) return std::nullopt;
      return handle(p, *t, b);
    });
  }

  // Whether the request carries the admin token (Authorization: Bearer, or ?token=); sends 401
  // (none) or 403 (a wrong one).
  bool admin(const Request& req, Response& res) {
    std::optional<std::string> given = bearerToken(req.get_header_value("Authorization"));
    if (!given && req.has_param("token")) given = req.get_param_value("token");
    if (!given) {
      res.set_header("WWW-Authenticate", "Bearer");
      sendError(res, 401, "no_token", "the admin pages need the admin token");
      return false;
    }
    if (!tokenMatches(*given, admin_sha)) {
      sendError(res, 403, "wrong_token", "the admin token is wrong");
      return false;
    }
    return true;
  }

  // ------------------------------------------------------------------ the route table

  using Handler = void (Impl::*)(const Request&, Response&);
  struct Route {
    const char* method;  // GET (and HEAD) or POST
    const char* pattern;
    Handler handler;
  };

  void routes() {
    static const Route kRoutes[] = {
        {"GET", "/", &Impl::getIndex},
        {"GET", kStaticRoute, &Impl::getStatic},
        {"GET", kMediaRoute, &Impl::getMedia},
        {"POST", "/api/session", &Impl::postSession},
        {"GET", "/api/trial", &Impl::getTrial},
        {"POST", "/api/event", &Impl::postEvent},
        {"POST", "/api/answer", &Impl::postAnswer},
        {"POST", "/api/questionnaire", &Impl::postQuestionnaire},
        {"GET", "/api/study", &Impl::getStudy},
        {"GET", "/api/examples", &Impl::getExamples},
        {"GET", "/admin", &Impl::getAdmin},
        {"GET", "/admin/progress", &Impl::getProgress},
        {"GET", "/admin/export.csv", &Impl::getExport},
    };
    for (const Route& r : kRoutes) {
      auto handler = [this, h = r.handler](const Request& req, Response& res) {
        (this->*h)(req, res);
      };
      if (std::strcmp(r.method, "POST") == 0)
        http.Post(r.pattern, handler);
      else
        http.Get(r.pattern, handler);
    }
  }

  void getIndex(const Request& req, Response& res) {
    if (web_dir.empty()) return sendError(res, 404, "not_found", "no participant pages");
    sendFile(req, res, web_dir + "/index.html", mimeType(".html"), "no-cache");
  }

  // Static assets: one file name (or vendor/NAME) of the page directory, nothing else.
  void getStatic(const Request& req, Response& res) {
    const std::optional<ServedFile> f = pageFile(web_dir, req.matches[1]);
    if (!f) return sendError(res, 404, "not_found", "no such asset");
    sendFile(req, res, f->path, f->mime, "no-cache");
  }

  // Stimulus files by their content's SHA-256 (the manifest's): the URL reveals nothing of
  // the condition and never changes for the same bytes, so it may be cached for a year.
  void getMedia(const Request& req, Response& res) {
    const std::optional<ServedFile> f = mediaFile(set, req.matches[1], req.matches[2]);
    if (!f) return sendError(res, 404, "not_found", "no such stimulus");
    sendFile(req, res, f->path, f->mime, "public, max-age=31536000, immutable");
  }

  void getTrial(const Request& req, Response& res) {
    std::lock_guard<std::mutex> lock(mu);
    if (Participant* p = participantOf(req, res)) sendJson(res, 200, bodies.trial(*p));
  }

  void getStudy(const Request&, Response& res) { sendJson(res, 200, bodies.study()); }

  void getExamples(const Request& req, Response& res) {
    std::lock_guard<std::mutex> lock(mu);
    if (Participant* p = participantOf(req, res)) sendJson(res, 200, bodies.examples(*p));
  }

  void getAdmin(const Request& req, Response& res) {
    if (!admin(req, res)) return;
    const std::string tq =
        req.has_param("token") ? "?token=" + percentEncode(req.get_param_value("token")) : "";
    std::lock_guard<std::mutex> lock(mu);
    res.set_header("Cache-Control", "no-store");
    res.set_content(adminHtml(progressJson(participants, clockMs(), slotHoldMs()), tq),
                    "text/html; charset=utf-8");
  }

  void getProgress(const Request& req, Response& res) {
    if (!admin(req, res)) return;
    std::lock_guard<std::mutex> lock(mu);
    sendJson(res, 200, progressJson(participants, clockMs(), slotHoldMs()));
  }

  void getExport(const Request& req, Response& res) {
    if (!admin(req, res)) return;
    std::lock_guard<std::mutex> lock(db_mu);
    res.set_header("Cache-Control", "no-store");
    res.set_header("Content-Disposition", "attachment; filename=\"responses.csv\"");
    res.set_content(rdb->exportCsv(), "text/csv; charset=utf-8");
  }

  // ------------------------------------------------------------------ the writes

  void postSession(const Request& req, Response& res) {
    std::optional<std::string> ids[3];
    const char* names[3] = {"PROLIFIC_PID", "STUDY_ID", "SESSION_ID"};
    for (int k = 0; k < 3; ++k) {
      if (!req.has_param(names[k])) continue;
      const std::string v = req.get_param_value(names[k]);
      if (!plainText(v, kMaxFieldChars))
        return sendError(res, 400, "bad_field",
                         std::string(names[k]) + ": at most " + std::to_string(kMaxFieldChars) +
                             " characters, no control characters");
      ids[k] = v;
    }
    std::unique_lock<std::mutex> lock(mu);
    if (!writable(res)) return;
    std::string id;
    do {
      id = "p-" + randomHex(8);
    } while (participants.contains(id));
    const std::string token = randomHex(32);
    const std::uint64_t seed = std::stoull(randomHex(8), nullptr, 16) & 0x7fffffffffffffffULL;
    const std::int64_t now = clockMs();
    const int list = leastFilledList(participants.heldSlots(now, slotHoldMs()));
    const std::vector<PlannedTrial> plan = planTrials(design, list, seed);
    Participant p;
    p.last_activity_ms = now;
    p.row = {id, ids[0], static_cast<std::int64_t>(seed), isoMs(now), std::nullopt};
    p.session = {sha256Hex(token), id, list, ids[0], ids[1], ids[2], isoMs(now)};
    std::vector<TrialRow> rows;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      TrialState t;
      t.row = {id,
               static_cast<std::int64_t>(i),
               plan[i].kind,
               plan[i].stimulus_ids,
               plan[i].correct_dimension,
               plan[i].correct_direction,
               plan[i].intent};
      t.ended.assign(plan[i].stimulus_ids.size(), false);
      rows.push_back(t.row);
      p.trials.push_back(std::move(t));
    }
    Pending w;
    w.batch = commits->enqueue(
        [this, prow = p.row, rows] {
          store->addParticipant(prow);
          for (const TrialRow& t : rows) store->addTrial(t);
        },
        [this, session = p.session] { rdb->addSession(session); });
    w.status = 201;
    w.body = json{{"token", token}, {"participant", id}, {"count", p.trials.size()}};
    participants.add(std::move(p));
    lock.unlock();
    replyWhenCommitted(w, res);
  }

  void postEvent(const Request& req, Response& res) {
    withCurrentTrial(req, res, [&](Participant& p, TrialState& t, const json& b) {
      return recordEvent(p, t, b, res);
    });
  }

  std::optional<Pending> recordEvent(Participant& p, TrialState& t, const json& b, Response& res) {
    if (!b.contains("position") || !b["position"].is_number_integer())
      return sendError(res, 400, "bad_field", "position: missing or not an integer"), std::nullopt;
    const auto pos = b["position"].get<std::int64_t>();
    if (pos < 0 || pos >= static_cast<std::int64_t>(t.ended.size()))
      return sendError(res, 400, "out_of_range",
                       "position: outside 0.." + std::to_string(t.ended.size() - 1)),
             std::nullopt;
    if (!b.contains("type") || !b["type"].is_string() ||
        !contains(kEventTypes, b["type"].get<std::string>()))
      return sendError(res, 400, "out_of_range",
                       "type: one of play, pause, seek, ended, stall, error, no_play"),
             std::nullopt;
    EventRow e;
    e.participant_id = p.row.id;
    e.trial_idx = t.row.idx;
    e.position = pos;
    e.stimulus_id = t.row.stimulus_ids[static_cast<std::size_t>(pos)];
    e.type = b["type"].get<std::string>();
    if (b.contains("media_time")) {
      if (!b["media_time"].is_number() || b["media_time"].get<double>() < 0)
        return sendError(res, 400, "bad_field", "media_time: not a number of seconds >= 0"),
               std::nullopt;
      e.media_time = b["media_time"].get<double>();
    }
    if (b.contains("detail")) {
      if (!b["detail"].is_string() || !plainText(b["detail"].get<std::string>(), kMaxDetailChars))
        return sendError(res, 400, "bad_field",
                         "detail: a string of at most " + std::to_string(kMaxDetailChars) +
                             " characters, no control characters"),
               std::nullopt;
      e.detail = b["detail"].get<std::string>();
    }
    e.received_ms = clockMs();
    e.received_at = isoMs(e.received_ms);
    applyEvent(t, e);
    p.last_activity_ms = e.received_ms;
    return Pending{commits->enqueue(nullptr, [this, e] { rdb->addEvent(e); }), 200,
                   json{{"recorded", true}, {"answerable", t.opened_ms.has_value()}}};
  }

  void postAnswer(const Request& req, Response& res) {
    withCurrentTrial(req, res, [&](Participant& p, TrialState& t, const json& b) {
      return recordAnswer(p, t, b, res);
    });
  }

  // The answer's own fields into `r`: a ranking's order as the roles, or a dimension and
  // direction (and whether an attention check passed). False after sending the 400.
  bool readAnswer(const TrialState& t, const json& b, ResponseRow& r, Response& res) const {
    if (t.row.kind == "ranking") {
      const auto it = b.find("order");
      std::vector<std::int64_t> order;
      if (it != b.end() && it->is_array())
        for (const json& v : *it)
          order.push_back(v.is_number_integer() ? v.get<std::int64_t>() : -1);
      std::vector<std::int64_t> sorted = order;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t n = t.row.stimulus_ids.size();
      bool ok = sorted.size() == n;
      for (std::size_t k = 0; ok && k < n; ++k) ok = sorted[k] == static_cast<std::int64_t>(k);
      if (!ok)
        return sendError(res, 400, "out_of_range",
                         "order: the clip positions 0.." + std::to_string(n - 1) +
                             ", each once, most appropriate first"),
               false;
      std::vector<std::string> roles;
      for (const std::int64_t k : order)
        roles.push_back(*set.entry(t.row.stimulus_ids[static_cast<std::size_t>(k)]).role);
      r.ranking = roles;
      return true;
    }
    const auto dim = b.find("dimension");
    const auto dir = b.find("direction");
    if (dim == b.end() || !dim->is_string() || !contains(kDims, dim->get<std::string>()))
      return sendError(res, 400, "out_of_range", "dimension: one of oac, spc, tmp, flt, pwr, rep"),
             false;
    if (dir == b.end() || !dir->is_string() ||
        !contains({"increase", "decrease"}, dir->get<std::string>()))
      return sendError(res, 400, "out_of_range", "direction: increase or decrease"), false;
    r.dimension = dim->get<std::string>();
    r.direction = dir->get<std::string>();
    // An attention check passes when the stated answer was given.
    if (t.row.kind == "attention")
      r.attention_passed =
          r.dimension == t.row.correct_dimension && r.direction == t.row.correct_direction;
    return true;
  }

  std::optional<Pending> recordAnswer(Participant& p, TrialState& t, const json& b, Response& res) {
    if (!t.opened_ms)
      return sendError(res, 409, "clips_not_played",
                       "every clip of the trial must have played to its end once"),
             std::nullopt;
    ResponseRow r;
    r.participant_id = p.row.id;
    r.trial_idx = t.row.idx;
    if (!readAnswer(t, b, r, res)) return std::nullopt;
    const std::int64_t now = clockMs();
    r.answered_at = isoMs(now);
    r.rt_ms = std::max<std::int64_t>(0, now - *t.opened_ms);
    r.plays = t.plays;
    p.last_activity_ms = now;
    std::optional<SessionEndRow> end;
    if (r.attention_passed) {
      ++p.attention_checks;
      if (!*r.attention_passed && ++p.attention_failed >= def.max_attention_failures) {
        p.ended = "attention_failed";
        end = SessionEndRow{p.row.id, *p.ended, r.answered_at};
      }
    }
    const bool last = !end && static_cast<std::size_t>(t.row.idx) + 1 == p.trials.size();
    const std::string completed = r.answered_at;
    // Committed (synchronous=FULL) before anything is acknowledged; the last answer and the
    // participant's completion in one transaction.
    Pending w;
    w.batch = commits->enqueue(
        [this, r, last, completed] {
          if (store->addResponse(r) == Store::Insert::kDuplicate)
            throw StudyError(opt.db_path,
                             "a second response for trial " + std::to_string(r.trial_idx));
          if (last) store->setCompleted(r.participant_id, completed);
        },
        end ? CommitQueue::Op([this, row = *end] { rdb->addSessionEnd(row); }) : nullptr);
    t.response = r;
    if (last) p.row.completed_at = completed;
    w.body = json{{"recorded", true}};
    w.body["next"] = bodies.trial(p);
    return w;
  }

  void postQuestionnaire(const Request& req, Response& res) {
    withParticipant(req, res,
                    [&](Participant& p, const json& b) { return recordQuestionnaire(p, b, res); });
  }

  std::optional<Pending> recordQuestionnaire(Participant& p, const json& b, Response& res) {
    if (p.ended)
      return sendError(res, 409, "session_ended", "this session has ended (" + *p.ended + ")"),
             std::nullopt;
    if (p.current() != p.trials.size())
      return sendError(res, 409, "not_finished", "the questionnaire comes after the last trial"),
             std::nullopt;
    if (def.questionnaire.empty())
      return sendError(res, 409, "no_questionnaire", "this study has no questionnaire"),
             std::nullopt;
    QuestionnaireRow q;
    q.participant_id = p.row.id;
    // Every question may be skipped.
    std::optional<std::string>* fields[] = {&q.age_range, &q.gender, &q.agent_experience};
    for (std::size_t k = 0; k < questions().size(); ++k) {
      const Question& question = questions()[k];
      const auto it = b.find(question.key);
      if (it == b.end() || it->is_null()) continue;
      if (std::find(def.questionnaire.begin(), def.questionnaire.end(), question.key) ==
          def.questionnaire.end())
        return sendError(res, 400, "out_of_range",
                         std::string(question.key) + ": not asked in this study"),
               std::nullopt;
      const auto& allowed = question.answers;
      if (!it->is_string() ||
          std::find(allowed.begin(), allowed.end(), it->get<std::string>()) == allowed.end())
        return sendError(res, 400, "out_of_range",
                         std::string(question.key) + ": not one of the listed answers"),
               std::nullopt;
      *fields[k] = it->get<std::string>();
    }
    q.answered_at = isoMs(clockMs());
    if (p.questionnaire)
      return sendError(res, 409, "already_answered", "the questionnaire is recorded already"),
             std::nullopt;
    p.questionnaire = true;
    return Pending{commits->enqueue(nullptr, [this, q] { rdb->addQuestionnaire(q); }), 200,
                   json{{"recorded", true}, {"next", bodies.done(p)}}};
  }

  // ------------------------------------------------------------------ httplib's settings

  void log(const Request& req, const Response& res) {
    if (opt.log == nullptr) return;
    // The path only: query strings can hold tokens.
    const std::string line = isoMs(clockMs()) + " " + req.remote_addr + " " + req.method + " " +
                             req.path + " " + std::to_string(res.status) + "\n";
    std::lock_guard<std::mutex> lock(log_mu);
    *opt.log << line << std::flush;
  }

  void configureHttp() {
    // One worker per connection for the connection's whole keep-alive life (httplib's model):
    // kWorkerThreads covers every participant's connection at the benchmark's 200, so none waits
    // in the queue for a kept-alive connection to close.
    http.new_task_queue = [] { return new httplib::ThreadPool(kWorkerThreads); };
    // Nagle's algorithm holds a response's second write (httplib writes the head, then the body)
    // until the client acknowledges the first, and the client delays that acknowledgement by up
    // to 40 ms: the median answer took 45 ms instead of 4 in the paced benchmark. Browsers set
    // TCP_NODELAY on their side too.
    http.set_tcp_nodelay(true);
    // SO_REUSEADDR only, not httplib's default SO_REUSEPORT: with that, a second server started
    // on a port already serving binds it too, and the kernel splits the participants between the
    // two (two databases). SO_REUSEADDR still lets a restarted server bind at once while the old
    // connections linger in TIME_WAIT.
    http.set_socket_options([this](int sock) {
      const int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
      listen_fd = sock;  // the listening socket: the only one the server's options are set on
    });
    http.set_payload_max_length(kMaxBodyBytes);
    http.set_read_timeout(kReadTimeoutS, 0);
    http.set_keep_alive_timeout(kKeepAliveTimeoutS);
    http.set_logger([this](const Request& req, const Response& res) { log(req, res); });
    http.set_pre_routing_handler([this](const Request& req, Response& res) {
      if (limiter.allow(req.remote_addr)) return httplib::Server::HandlerResponse::Unhandled;
      res.set_header("Retry-After", "1");
      sendError(res, 429, "rate_limited", "too many requests from this address; wait a second");
      return httplib::Server::HandlerResponse::Handled;
    });
    // Errors httplib raises itself (404 for no route, 413, 400 for a bad request line) get the
    // same JSON body as the handlers' own errors.
    http.set_error_handler(httplib::Server::HandlerWithResponse([](const Request&, Response& res) {
      if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
      const std::string code = res.status == 404   ? "not_found"
                               : res.status == 413 ? "too_large"
                                                   : "bad_request";
      sendError(res, res.status, code, "HTTP " + std::to_string(res.status));
      return httplib::Server::HandlerResponse::Handled;
    }));
    http.set_exception_handler([](const Request&, Response& res, std::exception_ptr ep) {
      std::string what = "internal error";
      try {
        std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      sendError(res, 500, "internal", what);
    });
  }
};

StudyServer::StudyServer(ServerOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
StudyServer::~StudyServer() = default;
int StudyServer::port() const { return impl_->port; }
const std::string& StudyServer::adminToken() const { return impl_->admin_token; }
std::size_t StudyServer::participantCount() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->participants.size();
}
bool StudyServer::run() { return impl_->http.listen_after_bind(); }
void StudyServer::stop() { impl_->http.stop(); }

}  // namespace gesturelab::study
