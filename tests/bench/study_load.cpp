// Load benchmark of the study runner: N concurrent simulated participants (default 200) on
// loopback, each a whole session through the JSON API (session, per trial an `ended` event per
// clip, then the answer), against an in-process server over a temporary database (rate limit
// off). Reports answers per second over the run, the answer requests' latency (median, p99,
// max) and checks that every acknowledged answer is in the database.
// Usage: study_load_bench [PARTICIPANTS] — the targets are >= 500 answers/s and p99 < 50 ms.
#include <httplib.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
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

int main(int argc, char** argv) {
  const int participants = argc > 1 ? std::atoi(argv[1]) : 200;
  testing::TempDir dir("gesturelab_study_load");
  testing::writeSet(dir.path() / "set");
  study::ServerOptions o;
  o.stimuli_dir = dir.file("set");
  o.db_path = dir.file("load.sqlite");
  o.port = 0;
  o.rate_limit = 0;
  study::StudyServer server(o);
  std::thread serving([&] { server.run(); });
  const int port = server.port();

  std::mutex mu;
  std::vector<double> latencies_ms;
  std::atomic<int> acked{0}, failed{0}, requests{0};
  const auto t0 = Clock::now();
  std::vector<std::thread> clients;
  for (int k = 0; k < participants; ++k)
    clients.emplace_back([&] {
      httplib::Client c("127.0.0.1", port);
      c.set_keep_alive(true);
      c.set_read_timeout(30);
      std::vector<double> mine;
      const auto r0 = c.Post("/api/session", "", "application/json");
      requests += 2;  // the session and the first trial
      if (!r0 || r0->status != 201) {
        ++failed;
        return;
      }
      const json s = json::parse(r0->body);
      const httplib::Headers auth = {{"Authorization", "Bearer " + s["token"].get<std::string>()}};
      const int count = s["count"];
      const auto rt = c.Get("/api/trial", auth);
      if (!rt || rt->status != 200) {
        ++failed;
        return;
      }
      json t = json::parse(rt->body);
      for (int i = 0; i < count; ++i) {
        for (const json& clip : t["clips"]) {
          const json e{{"trial", i}, {"position", clip["position"]}, {"type", "ended"}};
          const auto r = c.Post("/api/event", auth, e.dump(), "application/json");
          ++requests;
          if (!r || r->status != 200) {
            ++failed;
            return;
          }
        }
        const json a = t["kind"] == "ranking"
                           ? json{{"trial", i}, {"order", {0, 1, 2, 3}}}
                           : json{{"trial", i}, {"dimension", "spc"}, {"direction", "increase"}};
        const auto start = Clock::now();
        const auto r = c.Post("/api/answer", auth, a.dump(), "application/json");
        ++requests;
        mine.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
        if (!r || r->status != 200) {
          ++failed;
          return;
        }
        ++acked;
        t = json::parse(r->body)["next"];
      }
      std::lock_guard<std::mutex> lock(mu);
      latencies_ms.insert(latencies_ms.end(), mine.begin(), mine.end());
    });
  for (std::thread& t : clients) t.join();
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  server.stop();
  serving.join();

  sqlite3* db = nullptr;
  sqlite3_open_v2(o.db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*) FROM responses", -1, &st, nullptr);
  sqlite3_step(st);
  const int stored = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);

  std::sort(latencies_ms.begin(), latencies_ms.end());
  const auto q = [&](double p) {
    return latencies_ms.empty()
               ? 0.0
               : latencies_ms[std::min(latencies_ms.size() - 1,
                                       static_cast<std::size_t>(p * latencies_ms.size()))];
  };
  std::printf(
      "study_load: %d participants, %d answers acknowledged in %.2f s = %.0f answers/s "
      "(%.0f requests/s); answer latency median %.1f ms, p99 %.1f ms, max %.1f ms; %d failed; "
      "%d answers in the database\n",
      participants, acked.load(), seconds, acked / seconds, requests / seconds, q(0.5), q(0.99),
      latencies_ms.empty() ? 0.0 : latencies_ms.back(), failed.load(), stored);
  const bool ok = failed == 0 && stored == acked;
  if (!ok) std::printf("study_load: FAILED (lost or refused answers)\n");
  return ok ? 0 : 1;
}
