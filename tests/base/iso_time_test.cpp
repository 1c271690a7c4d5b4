#include "base/iso_time.h"

#include <gtest/gtest.h>

namespace gesturelab::base {
namespace {

constexpr std::int64_t kT0 = 1767225600000;  // 2026-01-01T00:00:00.000Z

TEST(IsoTime, RoundTripsWithMilliseconds) {
  EXPECT_EQ(isoMs(kT0), "2026-01-01T00:00:00.000Z");
  EXPECT_EQ(isoMs(kT0 + 1234), "2026-01-01T00:00:01.234Z");
  EXPECT_EQ(isoMs(kT0 - 1), "2025-12-31T23:59:59.999Z");
  for (std::int64_t ms : {kT0, kT0 + 1, kT0 + 999, kT0 + std::int64_t{86'400'000} * 59 + 7})
    EXPECT_EQ(parseIsoMs(isoMs(ms)), ms) << ms;
}

TEST(IsoTime, ReadsTimesWithoutOrWithFewerMillisecondDigits) {
  EXPECT_EQ(parseIsoMs("2026-01-01T00:00:01.234Z"), kT0 + 1234);
  EXPECT_EQ(parseIsoMs("2026-01-01T00:00:01Z"), kT0 + 1000);  // older databases' times
  EXPECT_EQ(parseIsoMs("2026-01-01T00:00:01.5Z"), kT0 + 1500);
  EXPECT_EQ(parseIsoMs("2026-01-01T00:00:01.05Z"), kT0 + 1050);
}

TEST(IsoTime, RefusesWhatIsNotATime) {
  for (const char* t : {"", "yesterday", "2026-01-01", "2026/01/01T00:00:00Z"})
    EXPECT_EQ(parseIsoMs(t), std::nullopt) << t;
}

}  // namespace
}  // namespace gesturelab::base
