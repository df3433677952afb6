#include "deprit/io/output_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

namespace deprit {
namespace {

namespace fs = std::filesystem;

class OutputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("deprit-output-file-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  std::set<std::string> names(const fs::path& d) const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(d)) out.insert(e.path().filename().string());
    return out;
  }

  fs::path dir_;
};

TEST_F(OutputFile, WritesTheWholeFileAndLeavesNoTemporary) {
  const std::string big(300000, 'x');
  write_file_atomically(dir_ / "a.txt", big);
  EXPECT_EQ(read(dir_ / "a.txt"), big);
  EXPECT_EQ(names(dir_), (std::set<std::string>{"a.txt"}));
}

TEST_F(OutputFile, AnUncommittedFileLeavesTheOldOneIntact) {
  write_file_atomically(dir_ / "a.txt", "old\n");
  {
    AtomicFile f(dir_ / "a.txt");
    f.write("new, but never committed");
    EXPECT_EQ(read(dir_ / "a.txt"), "old\n");  // a reader meanwhile sees the old file
  }
  EXPECT_EQ(read(dir_ / "a.txt"), "old\n");
  EXPECT_EQ(names(dir_), (std::set<std::string>{"a.txt"}));
}

TEST_F(OutputFile, StreamedWritesAppearOnlyAtCommit) {
  AtomicFile f(dir_ / "a.csv");
  for (int i = 0; i < 20000; ++i) f.write("0.1234567890123456,0.1234567890123456\n");
  EXPECT_FALSE(fs::exists(dir_ / "a.csv"));
  f.commit();
  EXPECT_EQ(fs::file_size(dir_ / "a.csv"), 20000u * 38u);
}

TEST_F(OutputFile, AReplacedFileKeepsItsPermissions) {
  write_file_atomically(dir_ / "private.json", "old");
  fs::permissions(dir_ / "private.json", fs::perms::owner_read | fs::perms::owner_write);
  write_file_atomically(dir_ / "private.json", "new");
  EXPECT_EQ(fs::status(dir_ / "private.json").permissions(), fs::perms::owner_read | fs::perms::owner_write);
}

TEST_F(OutputFile, AFullDeviceIsAnErrorNamingThePathAndTheReason) {
  try {
    write_file_atomically("/dev/full", std::string(100000, 'x'));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write /dev/full: No space left on device");
  }
  // The device is written, not replaced by a rename.
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
}

TEST_F(OutputFile, AMissingDirectoryIsAnError) {
  EXPECT_THROW(write_file_atomically(dir_ / "no" / "a.txt", "x"), std::runtime_error);
}

TEST_F(OutputFile, ASymbolicLinkIsFollowedAndKept) {
  write_file_atomically(dir_ / "real.txt", "old");
  fs::create_symlink("real.txt", dir_ / "link.txt");
  write_file_atomically(dir_ / "link.txt", "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.txt"));
  EXPECT_EQ(read(dir_ / "real.txt"), "new");
}

// RLIMIT_FSIZE is ulimit -f, a full disk that needs no file system of its own. In a child,
// which the limit must not outlive.
TEST_F(OutputFile, PastTheFileSizeLimitTheWriteFailsAndTheOldFileStays) {
  write_file_atomically(dir_ / "a.txt", "old");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_file_atomically(dir_ / "a.txt", std::string(100000, 'x'));
    } catch (const std::runtime_error& e) {
      ::_exit(std::string(e.what()).find("File too large") != std::string::npos ? 42 : 1);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 42);
  EXPECT_EQ(read(dir_ / "a.txt"), "old");
  EXPECT_EQ(names(dir_), (std::set<std::string>{"a.txt"}));
}

TEST_F(OutputFile, ASignalRemovesTheOpenTemporariesAndStillEndsTheProcess) {
  write_file_atomically(dir_ / "a.csv", "old");
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      remove_temporaries_on_signals();
      AtomicFile a(dir_ / "a.csv"), b(dir_ / "b.csv");
      a.write("half of it");
      b.write("half of it");
      ::kill(::getpid(), signal);
      ::_exit(0);  // not reached
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << signal;
    EXPECT_EQ(WTERMSIG(status), signal);
    EXPECT_EQ(read(dir_ / "a.csv"), "old");
    EXPECT_EQ(names(dir_), (std::set<std::string>{"a.csv"})) << signal;
  }
}

TEST_F(OutputFile, ACommittedFileIsNotRemovedByALaterSignal) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    remove_temporaries_on_signals();
    write_file_atomically(dir_ / "done.csv", "whole");
    AtomicFile open(dir_ / "open.csv");
    ::kill(::getpid(), SIGTERM);
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(read(dir_ / "done.csv"), "whole");
  EXPECT_EQ(names(dir_), (std::set<std::string>{"done.csv"}));
}

TEST_F(OutputFile, ADirectoryIsSwappedInWhole) {
  {
    AtomicDirectory d(dir_ / "cpp");
    d.write("a.hpp", "first");
    d.commit();
  }
  EXPECT_EQ(read(dir_ / "cpp" / "a.hpp"), "first");
  {
    AtomicDirectory d(dir_ / "cpp");
    d.write("b.hpp", "second");
    EXPECT_EQ(names(dir_ / "cpp"), (std::set<std::string>{"a.hpp"}));
    d.commit();
  }
  EXPECT_EQ(names(dir_ / "cpp"), (std::set<std::string>{"b.hpp"}));
  EXPECT_EQ(names(dir_), (std::set<std::string>{"cpp"}));
}

TEST_F(OutputFile, AnUncommittedDirectoryLeavesTheOldOne) {
  {
    AtomicDirectory d(dir_ / "cpp/");
    d.write("a.hpp", "old");
    d.commit();
  }
  {
    AtomicDirectory d(dir_ / "cpp");
    d.write("a.hpp", "half of the new");
  }
  EXPECT_EQ(read(dir_ / "cpp" / "a.hpp"), "old");
  EXPECT_EQ(names(dir_), (std::set<std::string>{"cpp"}));
}

TEST_F(OutputFile, AWriteErrorInADirectoryNamesTheTargetPath) {
  AtomicDirectory d(dir_ / "cpp");
  fs::remove_all(d.path());
  try {
    d.write("a.hpp", "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + (dir_ / "cpp" / "a.hpp").string() + ": No such file or directory");
  }
}

TEST_F(OutputFile, StaleTemporariesOfDeadProcessesAreRemoved) {
  // A pid above the kernel's pid_max (at most 2^22) runs no process.
  fs::create_directories(dir_ / ".cpp.tmp-9999999-0");
  write_file_atomically(dir_ / ".theory.json.tmp-9999999-3", "half");
  write_file_atomically(dir_ / (".keep.tmp-" + std::to_string(::getpid()) + "-0"), "ours");
  write_file_atomically(dir_ / ".tmp-9999999-0", "not our pattern");
  write_file_atomically(dir_ / "theory.json", "kept");
  remove_stale_temporaries(dir_);
  EXPECT_EQ(names(dir_), (std::set<std::string>{".keep.tmp-" + std::to_string(::getpid()) + "-0", ".tmp-9999999-0",
                                                "theory.json"}));
}

}  // namespace
}  // namespace deprit
