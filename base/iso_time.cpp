// ISO 8601 UTC times (base/iso_time.h).
#include "base/iso_time.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace gesturelab::base {

std::optional<std::int64_t> parseIsoMs(const std::string& t) {
  std::tm tm{};
  int ms = 0;
  int y, mo, d, h, mi, sec;
  char frac[8] = {};
  if (std::sscanf(t.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &y, &mo, &d, &h, &mi, &sec) != 6)
    return std::nullopt;
  if (t.size() > 20 && t[19] == '.' && std::sscanf(t.c_str() + 20, "%3[0-9]", frac) == 1) {
    ms = std::atoi(frac);
    for (std::size_t k = std::strlen(frac); k < 3; ++k) ms *= 10;
  }
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  tm.tm_sec = sec;
  return static_cast<std::int64_t>(timegm(&tm)) * 1000 + ms;
}

std::string isoMs(std::int64_t ms) {
  const std::time_t s = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<int>(ms % 1000));
  return buf;
}

}  // namespace gesturelab::base
