// Load benchmark of the study runner against an in-process server on loopback over a temporary
// database (rate limit off: every participant comes from 127.0.0.1). docs/study-runner.md,
// "Load benchmark", gives the design and the reasoning; in short:
//
//  paced     N participants (default 200) together offer RATE answers/s (default 600, the
//            target 500 with a margin): participant k answers every N / RATE seconds, its first
//            answer offset by k / RATE so that the answers are spread evenly over time. At each
//            scheduled time it sends its trial's requests (one `ended` event per clip, then the
//            answer) back to back, then waits for its next scheduled time; a trial that starts
//            late (the server fell behind) starts at once, so the lag shows instead of being
//            hidden (no coordinated omission). A finished participant starts a new session at
//            once. Runs SECONDS of schedule (default 10). The target: answers/s achieved = offered,
//            answer p99 < 50 ms.
//  flat-out  N participants each run one whole session as fast as the server answers (closed
//            loop, zero think time): the maximum throughput; by Little's law the mean latency is
//            then N / throughput whatever the server does.
//  media     one file of MEDIA_MIB MiB (default 64) served through the runner's file route:
//            whole, and in 1 MiB Range requests, against read() of the same file from the page
//            cache; every byte is compared.
//
// Both load modes check that every acknowledged answer is in the database afterwards.
// Usage: study_load_bench [PARTICIPANTS] [--mode all|paced|flat-out|media] [--rate ANSWERS_PER_S]
//        [--seconds S] [--media-mib MIB]
#include <arpa/inet.h>
#include <fcntl.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "study/server.h"
#include "study/study_set.h"
#include "temp_dir.h"

using namespace gesturelab;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Latencies (ms) from many threads; quantiles by rank (nearest rank, 0 <= p <= 1).
class Samples {
 public:
  void add(const std::vector<double>& mine) {
    std::lock_guard<std::mutex> lock(mu_);
    v_.insert(v_.end(), mine.begin(), mine.end());
  }
  void sort() { std::sort(v_.begin(), v_.end()); }
  double q(double p) const {
    if (v_.empty()) return 0;
    return v_[std::min(v_.size() - 1,
                       static_cast<std::size_t>(p * static_cast<double>(v_.size())))];
  }
  double max() const { return v_.empty() ? 0 : v_.back(); }
  std::size_t size() const { return v_.size(); }

 private:
  std::mutex mu_;
  std::vector<double> v_;
};

int storedAnswers(const std::string& db_path) {
  sqlite3* db = nullptr;
  int stored = -1;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT count(*) FROM responses", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      stored = sqlite3_column_int(st, 0);
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return stored;
}

// One participant's client: a keep-alive connection as a browser keeps one.
struct Participant {
  httplib::Client c;
  httplib::Headers auth;
  int count = 0;  // trials of the current session
  int index = 0;  // the next trial to answer
  json trial;     // its description (GET /api/trial, or the last answer's "next")
  explicit Participant(int port) : c("127.0.0.1", port) {
    c.set_keep_alive(true);
    c.set_read_timeout(30);
    c.set_tcp_nodelay(true);  // as browsers do
  }

  // POST /api/session and GET /api/trial; false when either failed.
  bool start(std::vector<double>& request_ms) {
    auto t = Clock::now();
    const auto r0 = c.Post("/api/session", "", "application/json");
    request_ms.push_back(msSince(t));
    if (!r0 || r0->status != 201) return false;
    const json s = json::parse(r0->body);
    auth = {{"Authorization", "Bearer " + s["token"].get<std::string>()}};
    count = s["count"];
    index = 0;
    t = Clock::now();
    const auto rt = c.Get("/api/trial", auth);
    request_ms.push_back(msSince(t));
    if (!rt || rt->status != 200) return false;
    trial = json::parse(rt->body);
    return true;
  }

  // The current trial's `ended` events and its answer; false when a request failed.
  bool answer(std::vector<double>& request_ms, std::vector<double>& answer_ms) {
    for (const json& clip : trial["clips"]) {
      const json e{{"trial", index}, {"position", clip["position"]}, {"type", "ended"}};
      const auto t = Clock::now();
      const auto r = c.Post("/api/event", auth, e.dump(), "application/json");
      request_ms.push_back(msSince(t));
      if (!r || r->status != 200) return false;
    }
    const json a = trial["kind"] == "ranking"
                       ? json{{"trial", index}, {"order", {0, 1, 2, 3}}}
                       : json{{"trial", index}, {"dimension", "spc"}, {"direction", "increase"}};
    const auto t = Clock::now();
    const auto r = c.Post("/api/answer", auth, a.dump(), "application/json");
    const double ms = msSince(t);
    request_ms.push_back(ms);
    answer_ms.push_back(ms);
    if (!r || r->status != 200) return false;
    trial = json::parse(r->body)["next"];
    ++index;
    return true;
  }
};

struct Server {
  testing::TempDir dir{"gesturelab_study_load"};
  study::ServerOptions o;
  std::unique_ptr<study::StudyServer> server;
  std::thread serving;

  explicit Server(const std::string& web_dir = "") {
    testing::writeSet(dir.path() / "set");
    o.stimuli_dir = dir.file("set");
    o.db_path = dir.file("load.sqlite");
    o.web_dir = web_dir;
    o.port = 0;
    o.rate_limit = 0;
    server = std::make_unique<study::StudyServer>(o);
    serving = std::thread([this] { server->run(); });
  }
  ~Server() { stop(); }
  void stop() {
    if (!serving.joinable()) return;
    server->stop();
    serving.join();
  }
  int port() const { return server->port(); }
};

struct LoadResult {
  int acked = 0, failed = 0, stored = 0;
  double seconds = 0;
  std::size_t requests = 0;
};

// Joins the clients, stops the server, and counts what they sent (read after the join) and what
// it stored; the time runs from t0 to the last client's end.
LoadResult finish(std::vector<std::thread>& clients, Server& s, Clock::time_point t0,
                  const std::atomic<int>& acked, const std::atomic<int>& failed,
                  const std::atomic<std::size_t>& sent) {
  for (std::thread& t : clients) t.join();
  LoadResult r;
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  s.stop();
  r.acked = acked;
  r.failed = failed;
  r.requests = sent;
  r.stored = storedAnswers(s.o.db_path);
  return r;
}

bool report(const char* mode, const LoadResult& r, Samples& answers, Samples& requests) {
  answers.sort();
  requests.sort();
  std::printf(
      "study_load %s: %d answers acknowledged in %.2f s = %.0f answers/s (%.0f requests/s); "
      "answer latency median %.1f ms, p99 %.1f ms, max %.1f ms; all requests p99 %.1f ms, max "
      "%.1f ms; %d failed; %d answers in the database\n",
      mode, r.acked, r.seconds, r.acked / r.seconds, static_cast<double>(r.requests) / r.seconds,
      answers.q(0.5), answers.q(0.99), answers.max(), requests.q(0.99), requests.max(), r.failed,
      r.stored);
  const bool ok = r.failed == 0 && r.stored == r.acked;
  if (!ok) std::printf("study_load %s: FAILED (lost or refused answers)\n", mode);
  return ok;
}

bool flatOut(int participants) {
  Server s;
  Samples answers, requests;
  std::atomic<int> acked{0}, failed{0};
  std::atomic<std::size_t> sent{0};
  const auto t0 = Clock::now();
  std::vector<std::thread> clients;
  for (int k = 0; k < participants; ++k)
    clients.emplace_back([&] {
      Participant p(s.port());
      std::vector<double> req_ms, ans_ms;
      bool ok = p.start(req_ms);
      while (ok && p.index < p.count) {
        ok = p.answer(req_ms, ans_ms);
        if (ok) ++acked;
      }
      if (!ok) ++failed;
      sent += req_ms.size();
      answers.add(ans_ms);
      requests.add(req_ms);
    });
  const LoadResult r = finish(clients, s, t0, acked, failed, sent);
  std::printf("study_load flat-out: %d participants, one whole session each, no think time\n",
              participants);
  return report("flat-out", r, answers, requests);
}

bool paced(int participants, double rate, double seconds) {
  Server s;
  Samples answers, requests, lag;
  std::atomic<int> acked{0}, failed{0};
  std::atomic<std::size_t> sent{0};
  const auto interval = std::chrono::duration<double>(participants / rate);
  const auto t0 = Clock::now() + std::chrono::milliseconds(200);  // every thread started
  const auto end = t0 + std::chrono::duration<double>(seconds);
  std::vector<std::thread> clients;
  for (int k = 0; k < participants; ++k)
    clients.emplace_back([&, k] {
      Participant p(s.port());
      std::vector<double> req_ms, ans_ms, lag_ms;
      auto next =
          t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(k / rate));
      bool ok = true;
      while (ok && next < end) {
        std::this_thread::sleep_until(next);
        lag_ms.push_back(std::max(0.0, msSince(next)));
        if (p.index == p.count) ok = p.start(req_ms);
        if (ok) ok = p.answer(req_ms, ans_ms);
        if (ok) ++acked;
        next += std::chrono::duration_cast<Clock::duration>(interval);
      }
      if (!ok) ++failed;
      sent += req_ms.size();
      answers.add(ans_ms);
      requests.add(req_ms);
      lag.add(lag_ms);
    });
  const LoadResult r = finish(clients, s, t0, acked, failed, sent);
  lag.sort();
  std::printf(
      "study_load paced: %d participants offering %.0f answers/s (one every %.3f s each) for "
      "%.0f s; trials started late by p99 %.1f ms, max %.1f ms\n",
      participants, rate, interval.count(), seconds, lag.q(0.99), lag.max());
  return report("paced", r, answers, requests);
}

// A minimal HTTP/1.1 client on one keep-alive loopback connection, for the media figure:
// httplib's client reads 4 KiB per poll()+recv() and would measure itself, not the server (a
// browser reads far larger pieces). Reads with 1 MiB recv() calls.
class RawClient {
 public:
  explicit RawClient(int port) : port_(port), buf_(1 << 20) {}
  ~RawClient() { disconnect(); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  // GET `path` (with `extra` header lines, each ending in CRLF); appends the body to `out` and
  // returns the status, or -1 on a transport or framing error.
  int get(const std::string& path, const std::string& extra, std::string& out) {
    if (fd_ < 0 && !connect()) return -1;
    const std::string req = "GET " + path +
                            " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: keep-alive\r\n" + extra +
                            "\r\n";
    if (::send(fd_, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size()))
      return -1;
    std::size_t end;
    while ((end = pending_.find("\r\n\r\n")) == std::string::npos)
      if (!fill()) return -1;
    const std::string head = pending_.substr(0, end + 2);
    pending_.erase(0, end + 4);
    int status = -1;
    std::sscanf(head.c_str(), "HTTP/1.1 %d", &status);
    std::size_t length = 0;
    bool close = false;  // the server ends the connection (httplib: after 5 requests)
    for (std::size_t at = 0; (at = head.find("\r\n", at)) != std::string::npos;) {
      at += 2;
      if (strncasecmp(head.c_str() + at, "Content-Length:", 15) == 0)
        length = std::strtoull(head.c_str() + at + 15, nullptr, 10);
      if (strncasecmp(head.c_str() + at, "Connection: close", 17) == 0) close = true;
    }
    const std::size_t first = std::min(length, pending_.size());
    out.append(pending_, 0, first);
    pending_.erase(0, first);
    std::size_t left = length - first;
    while (left > 0) {
      const ssize_t n = ::recv(fd_, buf_.data(), std::min(left, buf_.size()), 0);
      if (n <= 0) return -1;
      out.append(buf_.data(), static_cast<std::size_t>(n));
      left -= static_cast<std::size_t>(n);
    }
    if (close) disconnect();
    return status;
  }

 private:
  bool connect() {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port_));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) return true;
    disconnect();
    return false;
  }
  void disconnect() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    pending_.clear();
  }
  bool fill() {
    const ssize_t n = ::recv(fd_, buf_.data(), buf_.size(), 0);
    if (n <= 0) return false;
    pending_.append(buf_.data(), static_cast<std::size_t>(n));
    return true;
  }
  int port_;
  int fd_ = -1;
  std::vector<char> buf_;
  std::string pending_;
};

bool media(std::size_t mib) {
  testing::TempDir web("gesturelab_study_media");
  std::ofstream(web.file("index.html")) << "<!doctype html><title>media</title>\n";
  const std::size_t size = mib << 20;
  const std::string bytes = testing::clipBytes("media", size);
  std::ofstream(web.file("big.mp4"), std::ios::binary) << bytes;
  Server s(web.path().string());
  constexpr std::size_t kChunk = 1 << 20;
  constexpr int kRounds = 5;
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const auto mbps = [&](double ms) { return static_cast<double>(size) / 1e6 / (ms / 1000); };

  // read() of the file from the page cache (it was just written, and each round reads it all).
  std::vector<double> read_ms;
  std::vector<char> buf(kChunk);
  for (int round = 0; round < kRounds; ++round) {
    const int fd = ::open(web.file("big.mp4").c_str(), O_RDONLY | O_CLOEXEC);
    const auto t = Clock::now();
    std::size_t got = 0;
    ssize_t n;
    while ((n = ::read(fd, buf.data(), buf.size())) > 0) got += static_cast<std::size_t>(n);
    read_ms.push_back(msSince(t));
    ::close(fd);
    if (got != size) return std::printf("study_load media: FAILED (read %zu bytes)\n", got), false;
  }

  RawClient c(s.port());
  std::vector<double> whole_ms, range_ms;
  std::string got;
  got.reserve(size);
  bool same = true;
  for (int round = 0; round < kRounds; ++round) {
    got.clear();
    auto t = Clock::now();
    same = same && c.get("/static/big.mp4", "", got) == 200;
    whole_ms.push_back(msSince(t));
    same = same && got == bytes;
    got.clear();
    t = Clock::now();
    for (std::size_t at = 0; at < size && same; at += kChunk)
      same = c.get("/static/big.mp4",
                   "Range: bytes=" + std::to_string(at) + "-" + std::to_string(at + kChunk - 1) +
                       "\r\n",
                   got) == 206;
    range_ms.push_back(msSince(t));
    same = same && got == bytes;
  }
  s.stop();
  std::printf(
      "study_load media: a %zu MiB file, median of %d: read() from the page cache %.0f MB/s; "
      "served whole %.0f MB/s; in 1 MiB Range requests %.0f MB/s; %s\n",
      mib, kRounds, mbps(median(read_ms)), mbps(median(whole_ms)), mbps(median(range_ms)),
      same ? "every byte as on disk" : "FAILED (the bytes served differ from the file)");
  return same;
}

}  // namespace

int main(int argc, char** argv) {
  int participants = 200;
  std::string mode = "all";
  double rate = 600, seconds = 10;
  std::size_t media_mib = 64;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--mode" && has_value) {
      mode = argv[++i];
    } else if (a == "--rate" && has_value) {
      rate = std::atof(argv[++i]);
    } else if (a == "--seconds" && has_value) {
      seconds = std::atof(argv[++i]);
    } else if (a == "--media-mib" && has_value) {
      media_mib = static_cast<std::size_t>(std::atol(argv[++i]));
    } else if (!a.empty() && a[0] != '-') {
      participants = std::atoi(a.c_str());
    } else {
      std::fprintf(stderr,
                   "usage: study_load_bench [PARTICIPANTS] [--mode all|paced|flat-out|media] "
                   "[--rate ANSWERS_PER_S] [--seconds S] [--media-mib MIB]\n");
      return 2;
    }
  }
  if (participants < 1 || rate <= 0 || seconds <= 0 || media_mib < 1 ||
      (mode != "all" && mode != "paced" && mode != "flat-out" && mode != "media")) {
    std::fprintf(stderr, "study_load_bench: PARTICIPANTS, rate, seconds and MiB must be > 0\n");
    return 2;
  }
  bool ok = true;
  if (mode == "all" || mode == "paced") ok = paced(participants, rate, seconds) && ok;
  if (mode == "all" || mode == "flat-out") ok = flatOut(participants) && ok;
  if (mode == "all" || mode == "media") ok = media(media_mib) && ok;
  return ok ? 0 : 1;
}
