// libFuzzer target of the model-file reader (read_model: TOML, then every expression through
// the infix parser), under ASan and UBSan. Malformed input must be a ParseError or an
// invalid_argument with a message, and nothing else. Model files have no writer, so the
// property is a determinism one: what is read once is read the same way twice (the
// Hamiltonian's terms, written as text, give the same bytes).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "deprit/io/json.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/io/text.hpp"

namespace {
std::string hamiltonian_text(const deprit::Problem& p) {
  std::string out;
  for (const auto& h : p.hamiltonian) out += deprit::to_text(h) + "\n";
  return out;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string once;
  try {
    once = hamiltonian_text(deprit::read_model(text, "fuzz"));
  } catch (const deprit::ParseError&) {
    return 0;
  } catch (const std::invalid_argument& e) {
    if (std::string_view(e.what()).empty()) std::abort();
    return 0;
  }
  if (hamiltonian_text(deprit::read_model(text, "fuzz")) != once) {
    std::fprintf(stderr, "the same model read twice differs\n");
    std::abort();
  }
  return 0;
}
