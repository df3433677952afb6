#include "deprit/io/input_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace deprit {
namespace {

namespace fs = std::filesystem;

class InputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("deprit-input-file-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string message_of(const std::string& path, const InputLimit& limit) {
    try {
      read_input_file(path, limit);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no exception";
  }

  fs::path dir_;
};

TEST_F(InputFile, ReadsARegularFileWhole) {
  const std::string text(100000, 'a');
  std::ofstream(dir_ / "a") << text;
  EXPECT_EQ(read_input_file((dir_ / "a").string(), {100000}), text);
  std::ofstream(dir_ / "empty");
  EXPECT_EQ(read_input_file((dir_ / "empty").string(), {10}), "");
}

TEST_F(InputFile, RefusesWhatIsNotARegularFile) {
  EXPECT_EQ(message_of(dir_.string(), {1 << 20}), "cannot read '" + dir_.string() + "': it is a directory, not a regular file");
  EXPECT_EQ(message_of("/dev/zero", {1 << 20}), "cannot read '/dev/zero': it is a device, not a regular file");
  const std::string fifo = (dir_ / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(message_of(fifo, {1 << 20}), "cannot read '" + fifo + "': it is a pipe, not a regular file");  // no wait
  EXPECT_NE(message_of((dir_ / "missing").string(), {1}).find("No such file or directory"), std::string::npos);
}

TEST_F(InputFile, ALargerFileIsRefusedBeforeItIsRead) {
  // 1 GiB of holes: refused from its size, without reading or allocating it.
  const std::string sparse = (dir_ / "sparse").string();
  const int fd = ::open(sparse.c_str(), O_WRONLY | O_CREAT, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, off_t(1) << 30), 0);
  ::close(fd);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(message_of(sparse, {std::size_t(64) << 20, "raise it with --max-theory-mb"}),
            "cannot read '" + sparse + "': larger than the limit of 64 MiB (raise it with --max-theory-mb)");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  std::ofstream(dir_ / "eleven") << "01234567890";
  EXPECT_EQ(message_of((dir_ / "eleven").string(), {10}), "cannot read '" + (dir_ / "eleven").string() +
                                                               "': larger than the limit of 10 bytes");
  EXPECT_EQ(read_input_file((dir_ / "eleven").string(), {11}), "01234567890");
}

TEST(InputFileSize, SizesInWords) {
  EXPECT_EQ(size_text(1), "1 byte");
  EXPECT_EQ(size_text(1023), "1023 bytes");
  EXPECT_EQ(size_text(1024), "1 KiB");
  EXPECT_EQ(size_text(1536), "1.5 KiB");
  EXPECT_EQ(size_text(std::size_t(256) << 20), "256 MiB");
  EXPECT_EQ(size_text(std::size_t(1) << 30), "1 GiB");
}

}  // namespace
}  // namespace deprit
