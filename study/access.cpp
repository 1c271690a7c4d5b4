#include "study/access.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <sys/random.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

#include "study/error.h"
#include "study/server.h"

namespace gesturelab::study {

bool RateLimiter::allow(const std::string& client, Clock::time_point now) {
  if (rate_ <= 0) return true;
  const double capacity = rate_ * kRateBurstSeconds;
  std::lock_guard<std::mutex> lock(mu_);
  if (buckets_.size() > kMaxTrackedClients) buckets_.clear();
  auto [it, fresh] = buckets_.try_emplace(client, Bucket{capacity, now});
  Bucket& b = it->second;
  if (!fresh) {
    const double dt = std::chrono::duration<double>(now - b.last).count();
    b.tokens = std::min(capacity, b.tokens + dt * rate_);
    b.last = now;
  }
  if (b.tokens < 1) return false;
  b.tokens -= 1;
  return true;
}

std::optional<std::string> bearerToken(const std::string& authorization) {
  static const std::string kBearer = "Bearer ";
  if (authorization.rfind(kBearer, 0) != 0) return std::nullopt;
  return authorization.substr(kBearer.size());
}

bool tokenMatches(const std::string& given, const std::string& expected_sha256) {
  const std::string a = sha256Hex(given);
  return a.size() == expected_sha256.size() &&
         CRYPTO_memcmp(a.data(), expected_sha256.data(), a.size()) == 0;
}

std::string randomHex(std::size_t bytes) {
  std::vector<unsigned char> buf(bytes);
  std::size_t got = 0;
  while (got < bytes) {
    const ssize_t n = ::getrandom(buf.data() + got, bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw StudyError("getrandom", std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (const unsigned char b : buf) {
    out += kHex[b >> 4];
    out += kHex[b & 15];
  }
  return out;
}

std::string sha256Hex(const std::string& text) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(text.data(), text.size(), md, &len, EVP_sha256(), nullptr) != 1)
    throw StudyError("sha256", "EVP_Digest failed");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out += kHex[md[i] >> 4];
    out += kHex[md[i] & 15];
  }
  return out;
}

}  // namespace gesturelab::study
