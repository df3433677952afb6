#include "deprit/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <system_error>

namespace deprit {

namespace {
std::string error_text(int error) { return std::error_code(error, std::generic_category()).message(); }

std::string not_regular(mode_t mode) {
  const char* kind = S_ISDIR(mode)                    ? "a directory"
                     : S_ISFIFO(mode)                 ? "a pipe"
                     : S_ISCHR(mode) || S_ISBLK(mode) ? "a device"
                     : S_ISSOCK(mode)                 ? "a socket"
                                                      : nullptr;
  return kind ? std::string("it is ") + kind + ", not a regular file" : "not a regular file";
}
}  // namespace

std::string size_text(std::size_t bytes) {
  static const char* const units[] = {"KiB", "MiB", "GiB", "TiB"};
  if (bytes < 1024) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
  double v = static_cast<double>(bytes) / 1024;
  std::size_t u = 0;
  while (v >= 1024 && u + 1 < std::size(units)) v /= 1024, ++u;
  char text[32];
  std::snprintf(text, sizeof text, v < 10 && v != static_cast<double>(static_cast<long>(v)) ? "%.1f %s" : "%.0f %s", v,
                units[u]);
  return text;
}

std::string read_input_file(const std::string& path, const InputLimit& limit) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer before we can refuse it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw std::runtime_error("cannot open '" + path + "': " + error_text(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw std::runtime_error("cannot read '" + path + "': " + error_text(errno));
  if (!S_ISREG(st.st_mode)) throw std::runtime_error("cannot read '" + path + "': " + not_regular(st.st_mode));
  auto too_large = [&] {
    return std::runtime_error("cannot read '" + path + "': larger than the limit of " + size_text(limit.max_bytes) +
                              (limit.how_to_raise.empty() ? "" : " (" + std::string(limit.how_to_raise) + ")"));
  };
  if (static_cast<std::uintmax_t>(st.st_size) > limit.max_bytes) throw too_large();
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t used = 0;
  // The file may grow while we read: stop one byte past the cap.
  for (;;) {
    if (used == text.size()) {
      if (text.size() > limit.max_bytes) throw too_large();
      text.resize(std::min<std::size_t>(limit.max_bytes + 1, std::max<std::size_t>(2 * text.size(), 4096)));
    }
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot read '" + path + "': " + error_text(errno));
    }
    used += static_cast<std::size_t>(n);
  }
  if (used > limit.max_bytes) throw too_large();
  text.resize(used);
  return text;
}

}  // namespace deprit
