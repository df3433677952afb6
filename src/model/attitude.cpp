#include "deprit/model/attitude.hpp"

#include <stdexcept>

#include "deprit/io/model_file.hpp"

namespace deprit::attitude {

namespace {

// f on `symbols`, a set equal to f's (the series of problem() are on its own set; a caller
// that made an equal set of its own gets them on that one).
Series on(const SymbolSetPtr& symbols, const Series& f) {
  if (symbols == f.symbols()) return f;
  return Series::from_canonical(symbols, f.terms());
}

void require_attitude_symbols(const SymbolSetPtr& symbols, const char* what) {
  if (!symbols || !(*symbols == *problem().symbols))
    throw std::invalid_argument(std::string("attitude::") + what + ": the symbol set is not the attitude model's");
}

}  // namespace

const Problem& problem() {
  static const Problem p = [] {
    Problem read = read_model(model_text(), "models/attitude.toml");
    if (read.hamiltonian.size() != 3)
      throw std::logic_error("models/attitude.toml: the paper's Hamiltonian (3.1) has three terms H_0, H_1, H_2");
    return read;
  }();
  return p;
}

SymbolSetPtr symbol_set() { return problem().symbols; }

PhaseSpace phase_space(const SymbolSetPtr& s) {
  require_attitude_symbols(s, "phase_space");
  if (s == problem().symbols) return problem().phase_space();
  PhaseSpace space(s, problem().pairs);
  for (const auto& rule : problem().state_function_rules) {
    std::vector<std::pair<std::string, Series>> derivatives;
    for (const auto& [p, d] : rule.derivatives) derivatives.emplace_back(p, on(s, d));
    space.declare_state_function(rule.symbol, derivatives);
  }
  return space;
}

std::array<Series, 3> ordered_hamiltonian(const SymbolSetPtr& s) {
  require_attitude_symbols(s, "ordered_hamiltonian");
  const auto& H = problem().hamiltonian;
  return {on(s, H[0]), on(s, H[1]), on(s, H[2])};
}

Series hamiltonian(const SymbolSetPtr& s) {
  auto h = ordered_hamiltonian(s);
  return h[0] + h[1] + h[2] * Rational(1, 2);
}

LatexNotation latex_notation(int stage) { return problem().latex_notation(stage); }

std::vector<std::pair<std::string, Series>> equations_of_motion(const SymbolSetPtr& s) {
  const PhaseSpace space = phase_space(s);
  const Series K = hamiltonian(s);
  std::vector<std::pair<std::string, Series>> rates;
  for (const auto& [q, p] : space.pairs())
    rates.emplace_back("rate_" + s->angles()[q], partial_momentum(K, p, space));
  for (const auto& [q, p] : space.pairs()) rates.emplace_back("rate_" + s->symbols()[p], -partial_angle(K, q));
  return rates;
}

}  // namespace deprit::attitude
