// Outputs that appear whole or not at all.
//
// A file is written under a temporary name in its target's directory, flushed and fsynced,
// then renamed over the target: a reader, a crash, a full disk or a kill at any moment sees
// either the old file or the new one, never a mixture or a truncated file. A directory (the
// emitted C++ module) is built in a fresh directory beside its target and swapped in the
// same way. Every failure is a std::runtime_error "cannot write PATH: <errno text>", and
// the temporary is removed. A SIGINT, SIGTERM or SIGHUP removes the open temporary files
// too, once remove_temporaries_on_signals() is installed (the command line does); a
// SIGKILL, or a signal while a directory is written, can leave one behind, named
// ".NAME.tmp-PID-N" beside the target, which the next run into that directory removes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace deprit {

// std::runtime_error("cannot write " + path + ": " + strerror(error)).
[[noreturn]] void throw_write_error(const std::filesystem::path& path, int error);

// A target that exists and is not a regular file (a device such as /dev/null, a FIFO), and
// /dev/stdout, /dev/stderr, /dev/fd/N, are written in place, checked but not atomic: a
// rename would replace the device node, or the file behind the descriptor. A symbolic
// link is followed, the file it names replaced and the link kept.
class AtomicFile {
 public:
  // Creates the temporary in target's directory (which must exist).
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Without commit(), removes the temporary and leaves the target as it was.
  ~AtomicFile();

  // Buffered; a failed write of the buffer throws at once, so that a long output stops at
  // the first error.
  void write(std::string_view bytes);
  // Flush, fsync, rename over the target, fsync the directory.
  void commit();

  const std::filesystem::path& target() const noexcept { return target_; }

 private:
  void flush_buffer();

  std::filesystem::path target_, temporary_;
  int fd_ = -1;
  int slot_ = -1;  // in the registry of remove_temporaries_on_signals
  std::string buffer_;
};

// For a program (not for a library that shares the process with its host, such as Python,
// which has its own SIGINT): SIGINT, SIGTERM and SIGHUP, where their action is the default,
// first remove the AtomicFile temporaries open at that moment, then end the process as before.
void remove_temporaries_on_signals();

void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);
// The bytes of `source` (pdflatex's PDF, from a scratch directory) to `target`.
void copy_file_atomically(const std::filesystem::path& source, const std::filesystem::path& target);

class AtomicDirectory {
 public:
  // Creates an empty directory beside target (whose parent must exist).
  explicit AtomicDirectory(std::filesystem::path target);
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;
  // Without commit(), removes the new directory and all in it.
  ~AtomicDirectory();

  // A file of the new directory (fsynced; errors name the target's path, not the temporary's).
  void write(const std::string& name, std::string_view bytes);
  // Where the new contents go.
  const std::filesystem::path& path() const noexcept { return temporary_; }
  // Swaps the new directory in (renameat2 RENAME_EXCHANGE where the file system has it, so
  // that the target's name always names a whole directory) and removes the old one.
  void commit();

 private:
  std::filesystem::path target_, temporary_;
  bool committed_ = false;
};

// Removes the temporaries that killed processes left in `directory` (".NAME.tmp-PID-N"
// whose PID no longer runs). Only safe while holding the directory's DirectoryLock.
void remove_stale_temporaries(const std::filesystem::path& directory);

// Routes std::cout through a buffer of our own that writes to file descriptor 1 and keeps
// the errno of the first failed write (stdio's and iostreams' error flags lose it).
void use_checked_standard_output();
// Flushes std::cout; throws "cannot write standard output: <errno text>" if any write to
// it failed (a full disk, /dev/full, a closed pipe with SIGPIPE ignored).
void check_standard_output();

}  // namespace deprit
