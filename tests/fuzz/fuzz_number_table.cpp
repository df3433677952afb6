// libFuzzer target of the reader of deprit propagate --input (read_number_table), under ASan
// and UBSan. Malformed input must be a ParseError and nothing else, and what is read must
// round-trip: read -> write -> read -> write gives the same bytes twice.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "deprit/io/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  deprit::NumberTable table;
  try {
    table = deprit::read_number_table(text, "fuzz");
  } catch (const deprit::ParseError&) {
    return 0;
  }
  const std::string once = deprit::write_number_table(table);
  const std::string twice = deprit::write_number_table(deprit::read_number_table(once, "written"));
  if (once != twice) {
    std::fprintf(stderr, "round trip differs:\n%s\n---\n%s\n", once.c_str(), twice.c_str());
    std::abort();
  }
  return 0;
}
