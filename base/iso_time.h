// ISO 8601 UTC times with milliseconds, as the study database and the request log write them
// (formats.md section 14): one formatter and one reader for every module.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace gesturelab::base {

// YYYY-MM-DDTHH:MM:SS.mmmZ of `epoch_ms`, milliseconds since the Unix epoch.
std::string isoMs(std::int64_t epoch_ms);

// Milliseconds since the Unix epoch of YYYY-MM-DDTHH:MM:SS[.m[m[m]]]Z (older databases' times
// have no milliseconds); nullopt when `t` is not such a time.
std::optional<std::int64_t> parseIsoMs(const std::string& t);

}  // namespace gesturelab::base
