// SHA-256 (FIPS 180-4) through OpenSSL's EVP interface: the content hash of a stimulus's inputs
// and the checksum of every file the manifest lists.
#pragma once

#include <string>
#include <string_view>

namespace gesturelab::stimuli {

// An incremental SHA-256. RAII over an EVP_MD_CTX.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(std::string_view data);
  // The digest as 64 lower-case hex digits. The object cannot be updated afterwards.
  std::string hexDigest();

 private:
  void* ctx_;  // EVP_MD_CTX*
};

// SHA-256 of `data`, 64 lower-case hex digits.
std::string sha256Hex(std::string_view data);

// SHA-256 of a file's bytes, read in blocks. Throws StimuliError naming the path when it cannot
// be read.
std::string sha256File(const std::string& path);

}  // namespace gesturelab::stimuli
