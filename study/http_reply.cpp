#include "study/http_reply.h"

#include <httplib.h>

namespace gesturelab::study {

void sendJson(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json; charset=utf-8");
}

void sendError(httplib::Response& res, int status, const std::string& code,
               const std::string& message) {
  sendJson(res, status, nlohmann::json{{"error", code}, {"message", message}});
}

}  // namespace gesturelab::study
