// base/file_io.h: readFile's errors and binary safety; AtomicFile's invariant (the old file intact
// and no stray directory entry after any failure, a throw, an abandoned writer or a SIGKILL), its
// permissions and its re-openable name; both kinds of temporary.
#include "base/file_io.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/temp_dir.h"

namespace gesturelab::base {
namespace {

namespace fs = std::filesystem;

using gesturelab::testing::TempDir;

// Permission bits of `path`.
unsigned modeOf(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 01000;  // no such file: matches no mode
  return st.st_mode & 07777;
}

// Sets the umask for its lifetime.
class ScopedUmask {
 public:
  explicit ScopedUmask(mode_t mask) : old_(::umask(mask)) {}
  ~ScopedUmask() { ::umask(old_); }
  ScopedUmask(const ScopedUmask&) = delete;
  ScopedUmask& operator=(const ScopedUmask&) = delete;

 private:
  mode_t old_;
};

// The FileError that `run` throws; a test failure (and an empty error) when it throws none.
template <typename Run>
FileError expectFileError(Run&& run) {
  try {
    run();
  } catch (const FileError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a FileError";
  return FileError("", "no FileError");
}

// what() is "PATH: message", path() the path as given.
void expectNames(const FileError& e, const std::string& path) {
  EXPECT_EQ(e.path(), path);
  EXPECT_EQ(std::string(e.what()), path + ": " + e.message());
  EXPECT_FALSE(e.message().empty());
}

const std::string kBinary("a\0b\0\0c\n\r\xff\x01 end", 14);

// --- readFile -------------------------------------------------------------------------------

TEST(ReadFileTest, BinaryRoundTripKeepsNulBytes) {
  TempDir dir;
  const std::string path = dir.file("data.bin");
  writeFileAtomic(path, kBinary);
  const std::string back = readFile(path);
  EXPECT_EQ(back.size(), 14u);
  EXPECT_EQ(back, kBinary);
  writeFileAtomic(path, "");
  EXPECT_EQ(readFile(path), "");
  // Larger than one read() buffer.
  std::string big(200000, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 7);
  writeFileAtomic(path, big);
  EXPECT_EQ(readFile(path), big);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"data.bin"});
}

TEST(ReadFileTest, MissingFileNamesThePathAndTheReason) {
  TempDir dir;
  const std::string path = dir.file("missing.txt");
  const FileError e = expectFileError([&] { readFile(path); });
  expectNames(e, path);
  EXPECT_NE(e.message().find("No such file or directory"), std::string::npos) << e.what();
}

TEST(ReadFileTest, DirectoryIsAnError) {
  TempDir dir;
  const std::string path = dir.path().string();
  const FileError e = expectFileError([&] { readFile(path); });
  expectNames(e, path);
  EXPECT_NE(e.message().find("Is a directory"), std::string::npos) << e.what();
}

TEST(ReadFileTest, PathThroughARegularFileIsAnError) {
  TempDir dir;
  writeFileAtomic(dir.file("file"), "x");
  const std::string path = dir.file("file") + "/x";
  const FileError e = expectFileError([&] { readFile(path); });
  expectNames(e, path);
  EXPECT_NE(e.message().find("Not a directory"), std::string::npos) << e.what();  // ENOTDIR
}

TEST(ReadFileTest, UnreadableFileIsAnError) {
  TempDir dir;
  const std::string path = dir.file("secret");
  writeFileAtomic(path, "hidden");
  ASSERT_EQ(::chmod(path.c_str(), 0), 0);
  if (::geteuid() == 0) {
    // root reads a mode-000 file: nothing to check but that it still reads.
    EXPECT_EQ(readFile(path), "hidden");
    return;
  }
  const FileError e = expectFileError([&] { readFile(path); });
  expectNames(e, path);
  EXPECT_NE(e.message().find("Permission denied"), std::string::npos) << e.what();
}

// --- AtomicFile, both kinds of temporary ------------------------------------------------------

class AtomicFileTest : public ::testing::TestWithParam<AtomicFile::Temporary> {
 protected:
  bool unnamedWanted() const { return GetParam() == AtomicFile::Temporary::kUnnamedIfPossible; }
};

TEST_P(AtomicFileTest, CommitCreatesAndReplaces) {
  TempDir dir;
  const std::string path = dir.file("out.txt");
  {
    AtomicFile f(path, GetParam());
    EXPECT_EQ(f.path(), path);
    if (!unnamedWanted()) {
      EXPECT_FALSE(f.unnamed());
    }
    f.write("first");
    EXPECT_FALSE(fs::exists(path));  // not there before commit()
    f.commit();
    EXPECT_EQ(f.fd(), -1);
  }
  EXPECT_EQ(readFile(path), "first");
  {
    AtomicFile f(path, GetParam());
    f.write("sec");
    f.write("ond");
    EXPECT_EQ(readFile(path), "first");  // the old file until commit()
    f.commit();
  }
  EXPECT_EQ(readFile(path), "second");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.txt"});
}

TEST_P(AtomicFileTest, UncommittedFileLeavesNothing) {
  TempDir dir;
  const std::string path = dir.file("never.txt");
  {
    AtomicFile f(path, GetParam());
    f.write("data that is never committed");
    if (!f.unnamed()) {
      EXPECT_EQ(dir.entries().size(), 1u);  // the named temporary, for now
    }
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST_P(AtomicFileTest, WriterThatThrowsKeepsTheOldFile) {
  TempDir dir;
  const std::string path = dir.file("kept.bin");
  writeFileAtomic(path, kBinary);
  EXPECT_THROW(
      {
        AtomicFile f(path, GetParam());
        f.write("half of the new content");
        throw std::runtime_error("the writer failed");
      },
      std::runtime_error);
  EXPECT_EQ(readFile(path), kBinary);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"kept.bin"});
}

TEST_P(AtomicFileTest, FailedWriteKeepsTheOldFile) {
  TempDir dir;
  const std::string path = dir.file("kept.txt");
  writeFileAtomic(path, "old bytes");
  // A file size limit of 1 KiB makes the second write fail with EFBIG (SIGXFSZ ignored).
  struct rlimit old_limit {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old_limit;
  small.rlim_cur = 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  FileError e("", "");
  {
    AtomicFile f(path, GetParam());
    f.write(std::string(1000, 'n'));
    e = expectFileError([&] { f.write(std::string(4096, 'n')); });
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  expectNames(e, path);
  EXPECT_NE(e.message().find("File too large"), std::string::npos) << e.what();
  EXPECT_EQ(readFile(path), "old bytes");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"kept.txt"});
}

TEST_P(AtomicFileTest, FailedCommitKeepsTheTargetAndLeavesNoTemporary) {
  TempDir dir;
  const std::string path = dir.file("taken");
  AtomicFile f(path, GetParam());
  f.write("content");
  // A non-empty folder appears at the target before commit(): the rename must fail.
  fs::create_directories(dir.path() / "taken" / "inside");
  const FileError e = expectFileError([&] { f.commit(); });
  expectNames(e, path);
  EXPECT_TRUE(fs::is_directory(dir.path() / "taken" / "inside"));
  if (f.unnamed()) {
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken"});
  }
}

TEST_P(AtomicFileTest, NamedTemporaryIsRemovedAfterAFailedCommit) {
  TempDir dir;
  const std::string path = dir.file("taken");
  {
    AtomicFile f(path, GetParam());
    fs::create_directories(dir.path() / "taken" / "inside");
    EXPECT_THROW(f.commit(), FileError);
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"taken"});
}

TEST_P(AtomicFileTest, MisuseIsAnError) {
  TempDir dir;
  const std::string path = dir.file("once.txt");
  AtomicFile f(path, GetParam());
  f.write("x");
  f.commit();
  expectNames(expectFileError([&] { f.commit(); }), path);
  expectNames(expectFileError([&] { f.write("y"); }), path);
  EXPECT_EQ(readFile(path), "x");
}

TEST_P(AtomicFileTest, BadTargetsAreErrorsThatCreateNothing) {
  TempDir dir;
  expectNames(expectFileError([&] { AtomicFile("", GetParam()); }), "");
  const std::string folder = dir.path().string();
  expectNames(expectFileError([&] { AtomicFile(folder, GetParam()); }), folder);
  expectNames(expectFileError([&] { AtomicFile(folder + "/", GetParam()); }), folder + "/");
  const std::string missing = dir.file("no/such/dir/x.txt");
  const FileError e = expectFileError([&] { AtomicFile(missing, GetParam()); });
  expectNames(e, missing);
  EXPECT_NE(e.message().find("No such file or directory"), std::string::npos) << e.what();
  EXPECT_TRUE(dir.entries().empty());
}

TEST_P(AtomicFileTest, PermissionsAre0666LessTheUmask) {
  TempDir dir;
  const std::string path = dir.file("perm.txt");
  {
    ScopedUmask mask(022);
    AtomicFile f(path, GetParam());
    f.commit();
  }
  EXPECT_EQ(modeOf(path), 0644u);
  {
    // Replacing an existing file follows the same rule, whatever the old file's mode.
    ScopedUmask mask(077);
    AtomicFile f(path, GetParam());
    f.commit();
  }
  EXPECT_EQ(modeOf(path), 0600u);
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  {
    ScopedUmask mask(022);
    AtomicFile f(path, GetParam());
    f.commit();
  }
  EXPECT_EQ(modeOf(path), 0644u);
  const std::string other = dir.file("other.txt");
  {
    ScopedUmask mask(077);
    AtomicFile f(other, GetParam());
    f.commit();
  }
  EXPECT_EQ(modeOf(other), 0600u);
}

TEST_P(AtomicFileTest, OpenPathReopensTheTemporaryNotTheTarget) {
  // What libav's MP4 muxer does: open the output by name for writing (O_TRUNC), write, and for
  // +faststart open it again for reading.
  TempDir dir;
  const std::string path = dir.file("clip.bin");
  writeFileAtomic(path, "old");
  AtomicFile f(path, GetParam());
  if (f.unnamed()) {
    EXPECT_EQ(f.openPath(), "/proc/self/fd/" + std::to_string(f.fd()));
  }
  {
    const int w = ::open(f.openPath().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    ASSERT_GE(w, 0) << f.openPath();
    ASSERT_EQ(::write(w, "by name", 7), 7);
    ASSERT_EQ(::close(w), 0);
  }
  EXPECT_EQ(readFile(f.openPath()), "by name");
  EXPECT_EQ(readFile(path), "old");
  f.commit();
  EXPECT_EQ(readFile(path), "by name");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.bin"});
}

TEST_P(AtomicFileTest, RelativeTargetInTheCurrentDirectory) {
  TempDir dir;
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  {
    AtomicFile f("here.txt", GetParam());
    f.write("relative");
    if (!f.unnamed()) {
      EXPECT_EQ(f.openPath().rfind(".here.txt.tmp-", 0), 0u) << f.openPath();
    }
    f.commit();
  }
  fs::current_path(cwd);
  EXPECT_EQ(readFile(dir.file("here.txt")), "relative");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"here.txt"});
}

TEST_P(AtomicFileTest, KilledWriterLeavesTheOldFile) {
  TempDir dir;
  const std::string path = dir.file("target.txt");
  writeFileAtomic(path, "the old content");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child: half a new file, then it waits to be killed. It never returns into gtest.
    ::close(ready[0]);
    char unnamed = '?';
    try {
      AtomicFile f(path, GetParam());
      f.write(std::string(100000, 'n'));
      unnamed = f.unnamed() ? 'u' : 'n';
      if (::write(ready[1], &unnamed, 1) != 1) ::_exit(2);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(3);
    }
  }
  ::close(ready[1]);
  char unnamed = 0;
  const ssize_t got = ::read(ready[0], &unnamed, 1);
  ::close(ready[0]);
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_EQ(got, 1) << "the child did not open its AtomicFile";
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  EXPECT_EQ(readFile(path), "the old content");
  const std::vector<std::string> entries = dir.entries();
  if (unnamed == 'u') {
    EXPECT_EQ(entries, std::vector<std::string>{"target.txt"});  // O_TMPFILE: nothing left
  } else {
    // The named fallback: a killed process leaves its hidden temporary (and only that).
    EXPECT_FALSE(unnamedWanted()) << "this file system refused O_TMPFILE: the fallback was used";
    ASSERT_EQ(entries.size(), 2u);
    EXPECT_EQ(entries[0].rfind(".target.txt.tmp-", 0), 0u) << entries[0];
    EXPECT_EQ(entries[1], "target.txt");
  }
}

INSTANTIATE_TEST_SUITE_P(Temporaries, AtomicFileTest,
                         ::testing::Values(AtomicFile::Temporary::kUnnamedIfPossible,
                                           AtomicFile::Temporary::kNamed),
                         [](const ::testing::TestParamInfo<AtomicFile::Temporary>& info) {
                           return info.param == AtomicFile::Temporary::kNamed ? "Named" : "Unnamed";
                         });

TEST(AtomicFileKindTest, UnnamedTemporaryIsUsedWhereTheFileSystemAllowsIt) {
  // The test folder's file system (ext4, tmpfs, xfs, btrfs all support O_TMPFILE): if this
  // fails, the fallback is what is being used here, and a killed writer leaves its temporary.
  TempDir dir;
  AtomicFile f(dir.file("x"));
  EXPECT_TRUE(f.unnamed()) << "O_TMPFILE refused in " << dir.path();
  EXPECT_TRUE(dir.entries().empty());
}

// --- writeFileAtomic ------------------------------------------------------------------------

TEST(WriteFileAtomicTest, MissingDirectoryIsAnErrorThatCreatesNothing) {
  TempDir dir;
  const std::string path = dir.file("missing/out.json");
  const FileError e = expectFileError([&] { writeFileAtomic(path, "{}"); });
  expectNames(e, path);
  EXPECT_NE(e.message().find("No such file or directory"), std::string::npos) << e.what();
  EXPECT_TRUE(dir.entries().empty());
}

TEST(WriteFileAtomicTest, ReplacingKeepsNoOtherEntry) {
  TempDir dir;
  const std::string path = dir.file("a.txt");
  for (int i = 0; i < 5; ++i) writeFileAtomic(path, std::string(static_cast<std::size_t>(i), 'a'));
  EXPECT_EQ(readFile(path), "aaaa");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.txt"});
}

}  // namespace
}  // namespace gesturelab::base
