#include "deprit/io/directory_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>

namespace deprit {
namespace {

namespace fs = std::filesystem;

TEST(DirectoryLock, ASecondWriterIsRefusedUntilTheFirstIsDone) {
  const fs::path dir = fs::temp_directory_path() / ("deprit-lock-" + std::to_string(::getpid())) / "out";
  fs::remove_all(dir.parent_path());
  {
    std::optional<DirectoryLock> first;
    first.emplace(dir);  // creates the directory
    EXPECT_TRUE(fs::is_directory(dir));
    // flock binds open file descriptions, so a second lock in this process stands for a
    // second process.
    try {
      DirectoryLock second(dir);
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()),
                "another deprit is writing into " + dir.string() + "; wait for it to finish or choose another --out");
    }
    first.reset();
    EXPECT_NO_THROW(DirectoryLock again(dir));
  }
  fs::remove_all(dir.parent_path());
}

TEST(DirectoryLock, AFileIsNotADirectory) {
  EXPECT_THROW(DirectoryLock("/dev/null"), std::runtime_error);
}

}  // namespace
}  // namespace deprit
