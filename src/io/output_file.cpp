#include "deprit/io/output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <streambuf>
#include <system_error>

namespace deprit {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kBufferSize = 1 << 16;

std::string error_text(int error) { return std::error_code(error, std::generic_category()).message(); }

// Unique among this process's temporaries; the pid separates processes.
fs::path temporary_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string name = ".";  // appended: GCC 12 misreports -Wrestrict on a + chain
  name.append(target.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(counter++));
  return dir / name;
}

// All of `bytes`, across short writes and EINTR; the errno of the failure, or 0.
int write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

// The rename is durable only once the directory that holds the name is on disk.
void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the rename itself succeeded; durability is best effort here
  ::fsync(fd);
  ::close(fd);
}

fs::path parent_of(const fs::path& p) { return p.has_parent_path() ? p.parent_path() : fs::path("."); }

// The descriptor that /dev/stdout, /dev/stderr, /dev/fd/N or /proc/self/fd/N names, or -1.
int inherited_descriptor(const fs::path& path) {
  const std::string p = path.lexically_normal().string();
  if (p == "/dev/stdout") return STDOUT_FILENO;
  if (p == "/dev/stderr") return STDERR_FILENO;
  for (const std::string_view prefix : {"/dev/fd/", "/proc/self/fd/"})
    if (p.size() > prefix.size() && p.compare(0, prefix.size(), prefix) == 0 &&
        p.find_first_not_of("0123456789", prefix.size()) == std::string::npos && p.size() - prefix.size() < 9)
      return std::stoi(p.substr(prefix.size()));
  return -1;
}

// The temporaries open now, for the handler of remove_temporaries_on_signals: fixed slots,
// so that the handler touches no heap and takes no lock (unlink(2) is async-signal-safe).
// A path too long for a slot, or a file beyond the slots, goes unregistered; the next run
// into its directory still removes it (remove_stale_temporaries).
struct TemporarySlot {
  std::atomic<int> state{0};  // kFree, kFilling, kHeld
  char path[4096];
};
constexpr int kFree = 0, kFilling = 1, kHeld = 2;
static_assert(std::atomic<int>::is_always_lock_free);
TemporarySlot g_temporaries[16];

int register_temporary(const fs::path& path) {
  const std::string& p = path.native();
  if (p.size() >= sizeof(TemporarySlot::path)) return -1;
  for (int i = 0; i < static_cast<int>(std::size(g_temporaries)); ++i) {
    int expected = kFree;
    if (!g_temporaries[i].state.compare_exchange_strong(expected, kFilling)) continue;
    std::memcpy(g_temporaries[i].path, p.c_str(), p.size() + 1);
    g_temporaries[i].state.store(kHeld, std::memory_order_release);
    return i;
  }
  return -1;
}
void unregister_temporary(int& slot) {
  if (slot >= 0) g_temporaries[slot].state.store(kFree, std::memory_order_release);
  slot = -1;
}

extern "C" void remove_temporaries_and_reraise(int signal) {
  const int saved = errno;
  for (TemporarySlot& t : g_temporaries)
    if (t.state.load(std::memory_order_acquire) == kHeld) ::unlink(t.path);
  errno = saved;
  // SA_RESETHAND restored the default action: the process ends by the signal, as the
  // shell that sent it expects.
  ::raise(signal);
}

}  // namespace

void remove_temporaries_on_signals() {
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(signal, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;  // e.g. nohup's SIG_IGN
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_reraise;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    ::sigaction(signal, &action, nullptr);
  }
}

void throw_write_error(const fs::path& path, int error) {
  throw std::runtime_error("cannot write " + path.string() + ": " + error_text(error));
}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  buffer_.reserve(kBufferSize);
  // /dev/stdout and its kind name a descriptor this process already has (a regular file
  // perhaps, which a rename would replace): write to that descriptor.
  if (const int fd = inherited_descriptor(target_); fd >= 0) {
    fd_ = ::fcntl(fd, F_DUPFD_CLOEXEC, 3);
    if (fd_ < 0) throw_write_error(target_, errno);
    return;
  }
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw_write_error(target_, EISDIR);
    // A device or a pipe (/dev/stdout, /dev/null, a FIFO) cannot be replaced by a rename,
    // only written to: checked, but not atomic.
    fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) throw_write_error(target_, errno);
    return;
  }
  // Through a symbolic link, the file it names is replaced and the link kept.
  std::error_code ec;
  if (fs::is_symlink(target_, ec)) {
    const fs::path resolved = fs::weakly_canonical(target_, ec);
    if (!ec) target_ = resolved;
  }
  for (int attempt = 0; fd_ < 0; ++attempt) {
    temporary_ = temporary_beside(target_);
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && (errno != EEXIST || attempt > 100)) throw_write_error(target_, errno);
  }
  slot_ = register_temporary(temporary_);
  // A replaced file keeps its permissions (a private theory stays private).
  if (::stat(target_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::fchmod(fd_, st.st_mode & 07777);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    if (!temporary_.empty()) ::unlink(temporary_.c_str());
  }
  unregister_temporary(slot_);
}

void AtomicFile::flush_buffer() {
  if (fd_ < 0) throw std::logic_error("AtomicFile: write after commit");
  if (const int e = write_all(fd_, buffer_.data(), buffer_.size())) throw_write_error(target_, e);
  buffer_.clear();
}

void AtomicFile::write(std::string_view bytes) {
  if (buffer_.size() + bytes.size() > kBufferSize) {
    flush_buffer();
    if (bytes.size() > kBufferSize) {
      if (const int e = write_all(fd_, bytes.data(), bytes.size())) throw_write_error(target_, e);
      return;
    }
  }
  buffer_.append(bytes);
}

void AtomicFile::commit() {
  flush_buffer();
  if (temporary_.empty()) {  // a device or a pipe
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw_write_error(target_, errno);
    return;
  }
  if (::fsync(fd_) != 0) throw_write_error(target_, errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(temporary_.c_str());
    throw_write_error(target_, e);
  }
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    ::unlink(temporary_.c_str());
    throw_write_error(target_, e);
  }
  unregister_temporary(slot_);
  sync_directory(parent_of(target_));
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  AtomicFile f(target);
  f.write(bytes);
  f.commit();
}

void copy_file_atomically(const fs::path& source, const fs::path& target) {
  const int in = ::open(source.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) throw std::runtime_error("cannot read " + source.string() + ": " + error_text(errno));
  AtomicFile out(target);
  char buffer[kBufferSize];
  for (;;) {
    const ssize_t n = ::read(in, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(in);
      throw std::runtime_error("cannot read " + source.string() + ": " + error_text(e));
    }
    try {
      out.write(std::string_view(buffer, static_cast<std::size_t>(n)));
    } catch (...) {
      ::close(in);
      throw;
    }
  }
  ::close(in);
  out.commit();
}

AtomicDirectory::AtomicDirectory(fs::path target) : target_(std::move(target)) {
  // A trailing slash would make the temporary a child of the target instead of a sibling.
  if (target_.filename().empty()) target_ = target_.parent_path();
  for (int attempt = 0;; ++attempt) {
    temporary_ = temporary_beside(target_);
    if (::mkdir(temporary_.c_str(), 0777) == 0) break;
    if (errno != EEXIST || attempt > 100) throw_write_error(target_, errno);
  }
}

void AtomicDirectory::write(const std::string& name, std::string_view bytes) {
  const fs::path shown = target_ / name, path = temporary_ / name;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw_write_error(shown, errno);
  int e = write_all(fd, bytes.data(), bytes.size());
  if (e == 0 && ::fsync(fd) != 0) e = errno;
  if (::close(fd) != 0 && e == 0) e = errno;
  if (e != 0) throw_write_error(shown, e);
}

AtomicDirectory::~AtomicDirectory() {
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(temporary_, ignored);
}

void AtomicDirectory::commit() {
  sync_directory(temporary_);
  struct stat st {};
  const bool exists = ::lstat(target_.c_str(), &st) == 0;
  if (exists && !S_ISDIR(st.st_mode)) throw_write_error(target_, ENOTDIR);
  if (!exists) {
    if (::rename(temporary_.c_str(), target_.c_str()) != 0) throw_write_error(target_, errno);
    committed_ = true;
    sync_directory(parent_of(target_));
    return;
  }
  // After the exchange the temporary's name holds the old directory, which goes.
  if (::renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS) throw_write_error(target_, errno);
    // No exchange on this file system: two renames, with a moment in which the target's
    // name is free (the old directory is under `old` until the new one is in place).
    const fs::path old = temporary_beside(target_);
    if (::rename(target_.c_str(), old.c_str()) != 0) throw_write_error(target_, errno);
    if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
      const int e = errno;
      ::rename(old.c_str(), target_.c_str());
      throw_write_error(target_, e);
    }
    committed_ = true;
    sync_directory(parent_of(target_));
    std::error_code ignored;
    fs::remove_all(old, ignored);
    return;
  }
  committed_ = true;
  sync_directory(parent_of(target_));
  std::error_code ignored;
  fs::remove_all(temporary_, ignored);
}

void remove_stale_temporaries(const fs::path& directory) {
  std::error_code ec;
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    // ".NAME.tmp-PID-N"
    const std::string name = it->path().filename().string();
    const std::size_t tmp = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || tmp == std::string::npos || tmp == 0) continue;
    const std::size_t dash = name.find('-', tmp + 5);
    if (dash == std::string::npos || dash == tmp + 5 || dash + 1 == name.size()) continue;
    const std::string pid = name.substr(tmp + 5, dash - tmp - 5);
    if (pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos ||
        name.find_first_not_of("0123456789", dash + 1) != std::string::npos)
      continue;
    const pid_t owner = static_cast<pid_t>(std::stol(pid));
    if (owner == ::getpid() || ::kill(owner, 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    fs::remove_all(it->path(), ignored);
  }
}

namespace {

// std::cout's buffer: written to fd 1 with write(2), the first failure's errno kept.
class StandardOutputBuffer : public std::streambuf {
 public:
  StandardOutputBuffer() { setp(buffer_, buffer_ + sizeof buffer_); }
  int error() const noexcept { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (sync() != 0) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_, buffer_ + sizeof buffer_);
    if (error_ != 0) return -1;
    if (n > 0) error_ = write_all(STDOUT_FILENO, buffer_, n);
    return error_ == 0 ? 0 : -1;
  }

 private:
  char buffer_[kBufferSize];
  int error_ = 0;
};

StandardOutputBuffer* standard_output = nullptr;

}  // namespace

void use_checked_standard_output() {
  if (standard_output) return;
  // Never destroyed: std::cout is flushed after every static object's destructor has run.
  standard_output = new StandardOutputBuffer;
  std::cout.flush();
  std::cout.rdbuf(standard_output);
}

void check_standard_output() {
  std::cout.flush();
  const int error = standard_output ? standard_output->error() : 0;
  if (error != 0 || !std::cout) throw_write_error("standard output", error != 0 ? error : EIO);
}

}  // namespace deprit
