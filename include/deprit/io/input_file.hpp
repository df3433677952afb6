// Every file deprit reads (a theory, --input, --times) is read here: a regular file only
// (not a directory, a FIFO or a device such as /dev/zero, which would never end), and at
// most a cap of bytes, checked on the file's size before anything is read, so that a
// hostile or mistaken path costs neither memory nor time.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace deprit {

struct InputLimit {
  std::size_t max_bytes;
  // Says how to raise the cap, e.g. "raise it with --max-theory-mb"; empty when it is fixed.
  std::string_view how_to_raise = {};
};

// The whole file. std::runtime_error naming the path when it cannot be opened or read, is
// not a regular file, or is larger than the limit (the message names the limit).
std::string read_input_file(const std::string& path, const InputLimit& limit);

// "1.5 GiB", "64 KiB", "12 bytes": sizes in messages.
std::string size_text(std::size_t bytes);

}  // namespace deprit
