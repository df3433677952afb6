// libFuzzer target of the theory reader (deprit-series-1, read_series_json), under ASan and
// UBSan. A malformed document must be a ParseError, nothing else (an uncaught exception or
// a crash is a finding), and what is read must round-trip: read -> write -> read -> write
// gives the same bytes twice.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "deprit/io/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  deprit::SeriesDocument doc;
  try {
    doc = deprit::read_series_json(text, "fuzz");
  } catch (const deprit::ParseError&) {
    return 0;
  }
  const std::string once = deprit::write_series_json(doc);
  const std::string twice = deprit::write_series_json(deprit::read_series_json(once, "written"));
  if (once != twice) {
    std::fprintf(stderr, "round trip differs:\n%s\n---\n%s\n", once.c_str(), twice.c_str());
    std::abort();
  }
  return 0;
}
