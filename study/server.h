// The study runner's HTTP server (cpp-httplib): participant pages, stimulus files with HTTP
// Range, a JSON API and the admin pages over one study database (docs/study-runner.md has every
// route, body, status code and error body). One server per database file: it is the only
// writer while it runs, keeps each participant's progress in memory and rebuilds it from the
// database when it starts, so a restart (even after kill -9) resumes every participant at their
// first unanswered trial. Every answer is committed (synchronous=FULL) before its 200 is sent.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include "study/definition.h"

namespace gesturelab::study {

// The limits, each in one place (docs/study-runner.md, "Limits").
inline constexpr std::size_t kMaxBodyBytes = 16 * 1024;      // a request body larger is 413
inline constexpr std::size_t kMaxFieldChars = 256;           // query parameters, answer strings
inline constexpr std::size_t kMaxDetailChars = 2000;         // an event's free text
inline constexpr int kReadTimeoutS = 10;                     // a client that sends nothing more
inline constexpr int kKeepAliveTimeoutS = 2;                 // an idle keep-alive connection
inline constexpr int kWorkerThreads = 256;                   // connections served at once
inline constexpr int kListenBacklog = 1024;                  // connections waiting to be accepted
inline constexpr std::size_t kMediaPieceBytes = 256 * 1024;  // a file is sent in pieces this big
inline constexpr double kDefaultRateLimit = 100;             // requests/s per client address
inline constexpr double kRateBurstSeconds = 2;               // the bucket holds this many seconds
inline constexpr std::size_t kMaxTrackedClients = 100000;    // rate-limit buckets kept
inline constexpr const char* kDefaultRedirect = kDefaultRedirectUrl;  // study/definition.h

struct ServerOptions {
  // A study definition (study/definition.h); empty: the default study of the set, made of
  // `lists`, `completion_code` and `redirect`. With a definition those three must keep their
  // defaults (the definition sets them; a clash is a StudyError naming the option), and
  // `stimuli_dir` must be empty when the definition names its set (<stimuli dir>) and given
  // when it does not.
  std::string study_file;
  std::string stimuli_dir;  // a built stimulus set (its manifest.json)
  std::string db_path;      // created when absent, else opened and resumed
  std::string web_dir;      // the participant pages (study/web); empty: the API only
  std::string host = "127.0.0.1";
  int port = 8080;                          // 0: an ephemeral port, see StudyServer::port()
  std::string admin_token;                  // empty: a random one (StudyServer::adminToken())
  int lists = 1;                            // balanced lists of the default study (randomise.h)
  double rate_limit = kDefaultRateLimit;    // requests/s per client address; 0: no limit
  std::string completion_code;              // empty: no completion code and no redirect
  std::string redirect = kDefaultRedirect;  // CODE is replaced by the completion code
  std::ostream* log = nullptr;              // the request log (one line a request); null: none
  // The server's clock, ms since the Unix epoch (tests inject one); null: the system clock.
  std::function<std::int64_t()> clock;
};

class StudyServer {
 public:
  // Loads the set (StudyError naming the manifest and field), creates or opens the database
  // (StudyError naming it; refuses a database whose trials show clips the set lacks), rebuilds
  // the participants' progress and binds the address (StudyError when it cannot).
  explicit StudyServer(ServerOptions options);
  ~StudyServer();
  StudyServer(const StudyServer&) = delete;
  StudyServer& operator=(const StudyServer&) = delete;

  int port() const;  // the bound port (the chosen one for port 0)
  const std::string& adminToken() const;
  std::size_t participantCount() const;

  // Serves until stop(); returns false when listening failed.
  bool run();
  // Stops accepting, lets the requests in progress finish, makes run() return. Thread-safe,
  // but not async-signal-safe: see runUntilSignal.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Serves until SIGINT or SIGTERM: the signal handler only writes one byte to a pipe (nothing
// else is async-signal-safe); a watcher thread reads it and calls stop(). The previous signal
// dispositions are restored before it returns.
bool runUntilSignal(StudyServer& server);

// `bytes` random bytes from the kernel (getrandom), as lower-case hex.
std::string randomHex(std::size_t bytes);
// SHA-256 of `text` as 64 lower-case hex digits.
std::string sha256Hex(const std::string& text);

}  // namespace gesturelab::study
