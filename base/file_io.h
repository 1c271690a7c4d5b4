// Whole-file reading and atomic file replacement, shared by every layer (synthesis, rendering,
// and the tools built on them). Linux only (O_TMPFILE, /proc/self/fd, linkat, renameat).
//
// The rule for every output: a reader of `path` sees either the old file or the complete new
// one, never a partial write; a failure (an exception, a full disk, a killed process) leaves the
// old file's bytes and the directory's entries as they were. New files get the permissions
// 0666 less the umask, whether or not they replace an existing file.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace gesturelab::base {

// A failed file operation. what() is "PATH: message"; the message says what failed and, where
// the operating system gave a reason, ends with it (strerror, e.g. "No such file or directory").
class FileError : public std::runtime_error {
 public:
  FileError(std::string path, const std::string& message);

  // The path as the caller gave it (the target, for writes), not a temporary's name.
  const std::string& path() const { return path_; }
  // The message without the path prefix.
  const std::string& message() const { return message_; }

 private:
  std::string path_;
  std::string message_;
};

// The whole file, binary-safe (NUL bytes included). Throws FileError naming `path` when it does
// not exist, is a directory, cannot be opened (permission, a path component that is not a
// directory) or a read fails.
std::string readFile(const std::string& path);

// Replaces (or creates) `path` with exactly `content`, through an AtomicFile. Throws FileError
// naming `path`; on failure nothing on disk has changed.
void writeFileAtomic(const std::string& path, std::string_view content);

// A file written in place of `path` and put there by commit(), for writers that stream their
// output (the MP4 muxer, raw frames, PNG). RAII: an AtomicFile destroyed without a successful
// commit() leaves no trace, and the old file at `path` stays intact until commit() succeeds.
//
// The temporary lives in `path`'s own directory (so that the final rename stays on one file
// system) and is, where the file system allows it, an unnamed O_TMPFILE inode: a process killed
// mid-write (even by SIGKILL) then leaves nothing behind. Otherwise it is a hidden named file
// ".NAME.tmp-XXXXXX" created with O_EXCL (random suffix), removed by the destructor — but left
// behind by a process that is killed.
//
// Not thread-safe; one writer per object.
class AtomicFile {
 public:
  enum class Temporary {
    kUnnamedIfPossible,  // O_TMPFILE, falling back to a named temporary where it is refused
    kNamed,              // always the named temporary (the fallback; for tests)
  };

  // Opens the temporary, read-write, mode 0666 less the umask. Throws FileError naming `path`
  // when `path` is empty or names a directory, or its directory is missing or not writable.
  explicit AtomicFile(std::string path, Temporary kind = Temporary::kUnnamedIfPossible);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // The target path, as given.
  const std::string& path() const { return path_; }
  // The temporary's descriptor (O_RDWR, close-on-exec), owned by this object; -1 after commit().
  int fd() const { return fd_; }
  // A name by which the temporary can be opened again, for libraries that open their output by
  // name: "/proc/self/fd/N" for the unnamed temporary (valid in this process only, while the
  // AtomicFile lives), the named temporary's path otherwise. Opening it with O_TRUNC truncates
  // the temporary, never the target.
  const std::string& openPath() const { return open_path_; }
  // True when the temporary is an unnamed O_TMPFILE inode.
  bool unnamed() const { return unnamed_; }

  // Appends all of `data` at the descriptor's offset (retrying short writes and EINTR). Throws
  // FileError naming path().
  void write(std::string_view data);

  // fsync()s the data, puts the temporary in place of path() (the unnamed one is linked under a
  // hidden random name, then renamed; the named one is renamed) and fsync()s the directory.
  // Throws FileError naming path(): then the target is as it was. Calling it twice is an error.
  void commit();

 private:
  std::string path_;
  std::string name_;       // path_'s last component: the entry renamed over in dir_fd_
  std::string temp_name_;  // the named temporary's entry in dir_fd_; empty when unnamed
  std::string open_path_;
  int dir_fd_ = -1;
  int fd_ = -1;
  bool unnamed_ = false;
  bool committed_ = false;
};

}  // namespace gesturelab::base
