// The server's JSON replies (docs/study-runner.md, "JSON API"): every body a JSON object with
// `Cache-Control: no-store`, every error `{"error": CODE, "message": TEXT}`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace httplib {
struct Response;
}  // namespace httplib

namespace gesturelab::study {

void sendJson(httplib::Response& res, int status, const nlohmann::json& body);
void sendError(httplib::Response& res, int status, const std::string& code,
               const std::string& message);

}  // namespace gesturelab::study
