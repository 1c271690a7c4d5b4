// A small JSON client of the study runner's API (docs/study-runner.md, "JSON API") over
// cpp-httplib: what a participant's browser sends, for `gesturelab study simulate`. Plain HTTP
// only (the runner binds loopback; a TLS proxy in front of it is the operator's affair).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace gesturelab::study {

// How often a request is retried after 429 rate_limited (waiting Retry-After seconds, at least
// kRateLimitWaitMs) or a lost connection before the client gives up.
inline constexpr int kMaxRequestRetries = 20;
inline constexpr int kRateLimitWaitMs = 250;
inline constexpr int kClientTimeoutS = 30;  // connect, read and write timeouts

// http://HOST[:PORT][/PREFIX] split; StudyError (subject `--url`) for another scheme or a bad
// port.
struct ServerUrl {
  std::string host;
  int port = 80;
  std::string prefix;  // "" or "/something", no trailing '/'
};
ServerUrl parseServerUrl(const std::string& url);

struct ApiReply {
  int status = 0;
  nlohmann::json body;  // the parsed JSON body; null when it is not JSON
};

class ApiClient {
 public:
  explicit ApiClient(const ServerUrl& url);
  ~ApiClient();
  ApiClient(const ApiClient&) = delete;
  ApiClient& operator=(const ApiClient&) = delete;

  // The session token sent as `Authorization: Bearer` from now on (empty: none).
  void setToken(std::string token) { token_ = std::move(token); }

  // GET or POST `path` (the prefix is added; POST sends `body` as JSON, or an empty body with
  // Content-Length: 0 when it is null). Retries 429 and lost connections; throws StudyError
  // (subject: the method and path) when the server cannot be reached after the retries.
  ApiReply get(const std::string& path);
  ApiReply post(const std::string& path, const nlohmann::json& body);

 private:
  ApiReply send(bool post, const std::string& path, const nlohmann::json& body);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string prefix_;
  std::string token_;
};

}  // namespace gesturelab::study
