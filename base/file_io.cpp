// POSIX file I/O behind base/file_io.h: open/read/write on descriptors, O_TMPFILE with a named
// O_EXCL fallback, linkat through /proc/self/fd, renameat and fsync of the file and directory.
#include "base/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <string>

namespace gesturelab::base {
namespace {

// How many random names are tried before O_EXCL / linkat collisions count as a failure.
constexpr int kNameAttempts = 100;
// Characters of the temporary's random suffix ("XXXXXX" in ".NAME.tmp-XXXXXX").
constexpr int kSuffixLength = 6;
// The target's name is cut to this many bytes inside the temporary's name, so that the name
// stays under NAME_MAX (255) with the "." prefix and ".tmp-XXXXXX" suffix.
constexpr std::size_t kMaxNameInTemporary = 200;

// "what: strerror(err)".
std::string withReason(const std::string& what, int err) {
  return what + ": " + std::strerror(err);
}

// Closes `fd` (if open) keeping errno, for clean-up paths.
void closeQuietly(int fd) {
  if (fd < 0) return;
  const int saved = errno;
  ::close(fd);
  errno = saved;
}

// ".NAME.tmp-XXXXXX" with a fresh random suffix.
std::string temporaryName(const std::string& name) {
  static constexpr char kAlphabet[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  thread_local std::mt19937_64 rng{std::random_device{}()};
  std::uniform_int_distribution<std::size_t> pick(0, sizeof kAlphabet - 2);
  std::string out = "." + name.substr(0, kMaxNameInTemporary) + ".tmp-";
  for (int i = 0; i < kSuffixLength; ++i) out += kAlphabet[pick(rng)];
  return out;
}

}  // namespace

FileError::FileError(std::string path, const std::string& message)
    : std::runtime_error(path + ": " + message), path_(std::move(path)), message_(message) {}

std::string readFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(path, withReason("cannot open for reading", errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw FileError(path, withReason("cannot read", err));
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw FileError(path, withReason("cannot read", EISDIR));
  }
  std::string content;
  if (S_ISREG(st.st_mode) && st.st_size > 0) content.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw FileError(path, withReason("read error", err));
    }
    content.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return content;
}

void writeFileAtomic(const std::string& path, std::string_view content) {
  AtomicFile file(path);
  file.write(content);
  file.commit();
}

AtomicFile::AtomicFile(std::string path, Temporary kind) : path_(std::move(path)) {
  if (path_.empty()) throw FileError(path_, "the output path is empty");
  // The directory and the entry in it: "a/b/c" -> ("a/b", "c"), "c" -> (".", "c"), "/c" -> ("/",
  // "c").
  const std::size_t slash = path_.rfind('/');
  const std::string dir = slash == std::string::npos ? "."
                          : slash == 0               ? "/"
                                                     : path_.substr(0, slash);
  name_ = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  if (name_.empty() || name_ == "." || name_ == "..") {
    throw FileError(path_, "names a directory, not a file");
  }
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw FileError(path_, withReason("cannot write", EISDIR));
  }
  dir_fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd_ < 0) {
    throw FileError(path_, withReason("cannot open the directory '" + dir + "'", errno));
  }

  if (kind == Temporary::kUnnamedIfPossible) {
    fd_ = ::openat(dir_fd_, ".", O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
    if (fd_ >= 0) {
      open_path_ = "/proc/self/fd/" + std::to_string(fd_);
      // commit() and openPath() need /proc; without it, the named temporary is used instead.
      if (::access(open_path_.c_str(), F_OK) == 0) {
        unnamed_ = true;
        return;
      }
      ::close(fd_);
      fd_ = -1;
      open_path_.clear();
    }
    // Refused (EOPNOTSUPP, EISDIR on old kernels, EACCES, ...): try the named temporary, whose
    // error, if any, is the one reported.
  }

  for (int attempt = 0; attempt < kNameAttempts; ++attempt) {
    std::string candidate = temporaryName(name_);
    fd_ = ::openat(dir_fd_, candidate.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) {
      temp_name_ = std::move(candidate);
      open_path_ = slash == std::string::npos ? temp_name_
                   : slash == 0               ? "/" + temp_name_
                                              : dir + "/" + temp_name_;
      return;
    }
    if (errno != EEXIST) break;
  }
  const int err = errno;
  closeQuietly(dir_fd_);
  dir_fd_ = -1;
  throw FileError(path_, withReason("cannot create a temporary file in '" + dir + "'", err));
}

AtomicFile::~AtomicFile() {
  if (!committed_ && !temp_name_.empty() && dir_fd_ >= 0) {
    ::unlinkat(dir_fd_, temp_name_.c_str(), 0);
  }
  closeQuietly(fd_);
  closeQuietly(dir_fd_);
}

void AtomicFile::write(std::string_view data) {
  if (committed_) throw FileError(path_, "write after commit()");
  while (!data.empty()) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileError(path_, withReason("cannot write", errno));
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void AtomicFile::commit() {
  if (committed_) throw FileError(path_, "commit() called twice");
  if (::fsync(fd_) != 0) throw FileError(path_, withReason("cannot flush to disk", errno));
  if (unnamed_) {
    // An unnamed inode cannot be renamed: link it under a hidden name first (linkat refuses to
    // replace an existing entry), then rename that over the target.
    std::string linked;
    int err = 0;
    for (int attempt = 0; attempt < kNameAttempts; ++attempt) {
      std::string candidate = temporaryName(name_);
      if (::linkat(AT_FDCWD, open_path_.c_str(), dir_fd_, candidate.c_str(), AT_SYMLINK_FOLLOW) ==
          0) {
        linked = std::move(candidate);
        break;
      }
      err = errno;
      if (err != EEXIST) break;
    }
    if (linked.empty()) throw FileError(path_, withReason("cannot link the temporary file", err));
    if (::renameat(dir_fd_, linked.c_str(), dir_fd_, name_.c_str()) != 0) {
      err = errno;
      ::unlinkat(dir_fd_, linked.c_str(), 0);
      throw FileError(path_, withReason("cannot put the file in place", err));
    }
  } else if (::renameat(dir_fd_, temp_name_.c_str(), dir_fd_, name_.c_str()) != 0) {
    throw FileError(path_, withReason("cannot put the file in place", errno));
  }
  committed_ = true;
  ::close(fd_);
  fd_ = -1;
  // The new entry is durable once the directory is; file systems that cannot sync a directory
  // say EINVAL.
  if (::fsync(dir_fd_) != 0 && errno != EINVAL) {
    throw FileError(path_,
                    withReason("written, but the directory cannot be flushed to disk", errno));
  }
}

}  // namespace gesturelab::base
