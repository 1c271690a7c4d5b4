// Who may ask what (docs/study-runner.md, "Admin" and "Limits"): the rate limit per client
// address and the session and admin tokens as the requests carry them. The random hex the tokens
// are made of and the SHA-256 they are stored as (randomHex, sha256Hex) are declared in
// study/server.h, part of the server's interface, and defined in access.cpp.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace gesturelab::study {

// A token bucket per client address that holds kRateBurstSeconds of the rate and refills
// continuously; past kMaxTrackedClients addresses every bucket is forgotten. Thread-safe.
class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RateLimiter(double rate) : rate_(rate) {}  // requests/s; <= 0: no limit
  // Whether the client may send one more request at `now` (which takes one token when it may).
  bool allow(const std::string& client, Clock::time_point now = Clock::now());

 private:
  struct Bucket {
    double tokens = 0;
    Clock::time_point last;
  };
  double rate_;
  std::mutex mu_;
  std::map<std::string, Bucket> buckets_;
};

// The token of an `Authorization: Bearer TOKEN` header value; nullopt for any other value.
std::optional<std::string> bearerToken(const std::string& authorization);

// Whether `given` is the token whose SHA-256 (sha256Hex) is `expected_sha256`: both sides are
// hashed, so they have equal lengths, and compared with CRYPTO_memcmp, whose time does not depend
// on where they differ.
bool tokenMatches(const std::string& given, const std::string& expected_sha256);

}  // namespace gesturelab::study
