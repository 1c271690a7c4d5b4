#include "study/http_client.h"

#include <httplib.h>

#include <chrono>
#include <thread>

#include "study/error.h"

namespace gesturelab::study {

ServerUrl parseServerUrl(const std::string& url) {
  const std::string scheme = "http://";
  if (url.rfind(scheme, 0) != 0)
    throw StudyError("--url", "'" + url + "' is not an http:// URL (the runner speaks plain HTTP)");
  std::string rest = url.substr(scheme.size());
  ServerUrl u;
  const std::size_t slash = rest.find('/');
  if (slash != std::string::npos) {
    u.prefix = rest.substr(slash);
    rest = rest.substr(0, slash);
    while (!u.prefix.empty() && u.prefix.back() == '/') u.prefix.pop_back();
  }
  const std::size_t colon = rest.rfind(':');
  u.host = rest.substr(0, colon);
  if (colon != std::string::npos) {
    const std::string port = rest.substr(colon + 1);
    if (port.empty() || port.size() > 5 ||
        port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) < 1 ||
        std::stoi(port) > 65535)
      throw StudyError("--url", "'" + url + "' has no valid port (1..65535)");
    u.port = std::stoi(port);
  }
  if (u.host.empty()) throw StudyError("--url", "'" + url + "' names no host");
  return u;
}

struct ApiClient::Impl {
  httplib::Client client;
  Impl(const std::string& host, int port) : client(host, port) {}
};

ApiClient::ApiClient(const ServerUrl& url)
    : impl_(std::make_unique<Impl>(url.host, url.port)), prefix_(url.prefix) {
  impl_->client.set_keep_alive(true);
  impl_->client.set_connection_timeout(kClientTimeoutS, 0);
  impl_->client.set_read_timeout(kClientTimeoutS, 0);
  impl_->client.set_write_timeout(kClientTimeoutS, 0);
}

ApiClient::~ApiClient() = default;

ApiReply ApiClient::get(const std::string& path) { return send(false, path, nullptr); }
ApiReply ApiClient::post(const std::string& path, const nlohmann::json& body) {
  return send(true, path, body);
}

ApiReply ApiClient::send(bool post, const std::string& path, const nlohmann::json& body) {
  httplib::Headers headers;
  if (!token_.empty()) headers.emplace("Authorization", "Bearer " + token_);
  const std::string full = prefix_ + path;
  const std::string text = body.is_null() ? "" : body.dump();
  std::string last_error;
  for (int attempt = 0; attempt <= kMaxRequestRetries; ++attempt) {
    httplib::Result r = post ? impl_->client.Post(full.c_str(), headers, text, "application/json")
                             : impl_->client.Get(full.c_str(), headers);
    if (!r) {  // a lost connection: a browser's fetch would be retried by the page
      last_error = httplib::to_string(r.error());
      std::this_thread::sleep_for(std::chrono::milliseconds(kRateLimitWaitMs));
      continue;
    }
    if (r->status == 429) {
      int wait_ms = kRateLimitWaitMs;
      if (r->has_header("Retry-After")) {
        try {
          wait_ms = std::max(wait_ms, 1000 * std::stoi(r->get_header_value("Retry-After")));
        } catch (const std::exception&) {
        }
      }
      last_error = "429 rate_limited";
      std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
      continue;
    }
    ApiReply reply;
    reply.status = r->status;
    reply.body = nlohmann::json::parse(r->body, nullptr, false);
    if (reply.body.is_discarded()) reply.body = nullptr;
    return reply;
  }
  throw StudyError(
      std::string(post ? "POST " : "GET ") + full,
      "no answer after " + std::to_string(kMaxRequestRetries) + " retries (" + last_error + ")");
}

}  // namespace gesturelab::study
