// One writer per output directory: an advisory lock (flock) on the directory itself, held
// for the lifetime of the object, so that two deprit runs into the same --out cannot mix
// their files. A second run refuses at once rather than waiting: a wait could last the
// hours of a high-order theory with nothing said, and a script that starts two runs into
// one directory has a bug worth reporting. The lock dies with the process (no stale lock
// file to clean up after a crash) and binds only deprit, not other programs.
#pragma once

#include <filesystem>

namespace deprit {

class DirectoryLock {
 public:
  // Creates the directory if it is missing. Throws std::runtime_error "another deprit is
  // writing into DIR" if another process holds the lock, or naming the errno otherwise.
  explicit DirectoryLock(const std::filesystem::path& directory);
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock();

 private:
  int fd_ = -1;
};

}  // namespace deprit
