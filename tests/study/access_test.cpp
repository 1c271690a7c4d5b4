// The rate limit and the tokens (study/access.h): a bucket per address that refills with time,
// the Bearer header, the admin token's comparison, and the hex the tokens are made of.
#include "study/access.h"

#include <gtest/gtest.h>

#include <set>

#include "study/server.h"

namespace gesturelab::study {
namespace {

using Clock = RateLimiter::Clock;
using std::chrono::milliseconds;

TEST(AccessTest, TheBucketHoldsTwoSecondsOfTheRateAndRefills) {
  RateLimiter limiter(5);  // 5 requests/s: a bucket of 10
  const Clock::time_point t0{};
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(limiter.allow("a", t0)) << k;
  EXPECT_FALSE(limiter.allow("a", t0));
  EXPECT_TRUE(limiter.allow("b", t0));                       // every address its own
  EXPECT_FALSE(limiter.allow("a", t0 + milliseconds(100)));  // half a token back
  EXPECT_TRUE(limiter.allow("a", t0 + milliseconds(200)));   // one token
  EXPECT_FALSE(limiter.allow("a", t0 + milliseconds(200)));
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(limiter.allow("a", t0 + milliseconds(60000))) << k;
  EXPECT_FALSE(limiter.allow("a", t0 + milliseconds(60000)));  // never more than the bucket
}

TEST(AccessTest, RateZeroIsNoLimit) {
  RateLimiter limiter(0);
  for (int k = 0; k < 10000; ++k) ASSERT_TRUE(limiter.allow("a", Clock::time_point{}));
}

TEST(AccessTest, BearerTokens) {
  EXPECT_EQ(bearerToken("Bearer abc"), "abc");
  EXPECT_EQ(bearerToken("Bearer "), "");
  EXPECT_EQ(bearerToken("Bearer a b"), "a b");
  EXPECT_EQ(bearerToken("bearer abc"), std::nullopt);
  EXPECT_EQ(bearerToken("Basic abc"), std::nullopt);
  EXPECT_EQ(bearerToken("Bearerabc"), std::nullopt);
  EXPECT_EQ(bearerToken(""), std::nullopt);
}

TEST(AccessTest, TokensAreComparedAsTheirHashes) {
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string sha = sha256Hex("secret");
  EXPECT_TRUE(tokenMatches("secret", sha));
  EXPECT_FALSE(tokenMatches("secret ", sha));
  EXPECT_FALSE(tokenMatches("", sha));
  EXPECT_FALSE(tokenMatches(sha, sha));  // the hash itself is not the token
}

TEST(AccessTest, RandomHexHasTheLengthAndDiffers) {
  std::set<std::string> seen;
  for (int k = 0; k < 100; ++k) {
    const std::string h = randomHex(16);
    ASSERT_EQ(h.size(), 32u);
    ASSERT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos) << h;
    seen.insert(h);
  }
  EXPECT_EQ(seen.size(), 100u);
  EXPECT_EQ(randomHex(0), "");
}

}  // namespace
}  // namespace gesturelab::study
