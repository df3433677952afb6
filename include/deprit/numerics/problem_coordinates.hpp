// The values of a problem's symbols at a state of its phase space, for the generic
// propagator (numerics/propagator.hpp): the momenta are coordinates of the state, the
// parameters are fixed, and the state functions follow from the model's [values] formulas
// (io/formula.hpp). A state where a coordinate is not finite, a value is not a real
// number, or a symbol the theory divides by is zero is refused with a std::domain_error
// that names it.
//
// Newton's chart (numerics/propagator.hpp) is the model's [chart]: each of its coordinates
// stands in for a momentum, e.g. J = acos(N/M) for N, whose difference steps near |N| = M
// would leave the domain and whose rounding there resolves J to only ε/sin J.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/problem.hpp"

namespace deprit {

// Which symbols the series divide by: those with a negative exponent in some term.
inline std::vector<bool> divisor_symbols(const std::vector<const Series*>& series) {
  std::vector<bool> divides;
  for (const Series* s : series) {
    divides.resize(s->symbols()->symbol_count(), false);
    for (const auto& term : s->terms()) {
      const TermSpec t = s->unpack(term);
      for (std::size_t i = 0; i < t.exponents.size(); ++i)
        if (t.exponents[i] < 0) divides[i] = true;
    }
  }
  return divides;
}

template <class T, std::size_t P>
class ProblemCoordinates {
 public:
  // `parameters` holds a value for each of the problem's parameters, by name; `divisors`
  // (divisor_symbols of the series the propagator evaluates) the symbols that may not be
  // zero. std::invalid_argument for a problem of another dimension, a problem with state
  // functions but no [values], or a parameter that is unknown, missing, repeated or not finite.
  ProblemCoordinates(const Problem& problem, const std::vector<std::pair<std::string, T>>& parameters,
                     std::vector<bool> divisors = {})
      : symbols_(problem.symbols), divisors_(std::move(divisors)) {
    using std::isfinite;
    if (problem.pairs.size() != P)
      throw std::invalid_argument("the model '" + problem.name + "' has " + std::to_string(problem.pairs.size()) +
                                  " canonical pairs, not " + std::to_string(P));
    if (!problem.state_functions.empty() && problem.state_values.size() != problem.state_functions.size())
      throw std::invalid_argument("the model '" + problem.name +
                                  "' gives no [values] for its state functions, which propagation needs");
    for (std::size_t k = 0; k < P; ++k) {
      coordinate_names_[k] = problem.pairs[k].first;
      coordinate_names_[P + k] = problem.pairs[k].second;
      momentum_symbol_[k] = *symbols_->find_symbol(problem.pairs[k].second);
    }
    values_.assign(symbols_->symbol_count(), T(0));
    std::vector<bool> given(symbols_->symbol_count(), false);
    for (const auto& [name, value] : parameters) {
      const auto i = symbols_->find_symbol(name);
      if (!i || std::find(problem.parameters.begin(), problem.parameters.end(), name) == problem.parameters.end())
        throw std::invalid_argument("'" + name + "' is not a parameter of the model '" + problem.name + "'" +
                                    list("its parameters are ", problem.parameters));
      if (given[*i]) throw std::invalid_argument("the parameter '" + name + "' is given twice");
      if (!isfinite(value)) throw std::invalid_argument("the parameter '" + name + "' is not finite");
      given[*i] = true;
      values_[*i] = value;
    }
    for (const auto& name : problem.parameters)
      if (!given[*symbols_->find_symbol(name)])
        throw std::invalid_argument("no value for the parameter '" + name + "'" + list("give ", problem.parameters));
    for (const ChartCoordinate& c : problem.chart) {
      const auto k = std::find_if(problem.pairs.begin(), problem.pairs.end(),
                                  [&](const auto& pair) { return pair.second == c.momentum; });
      chart_.push_back({static_cast<std::size_t>(k - problem.pairs.begin()), c.name, c.value, c.inverse});
    }
    for (std::size_t f = 0; f < problem.state_values.size(); ++f)
      state_functions_.emplace_back(*symbols_->find_symbol(problem.state_functions[f]), problem.state_values[f]);
    for (std::size_t i = 0; i < divisors_.size() && i < values_.size(); ++i)
      if (divisors_[i] && given[i] && values_[i] == T(0))
        throw std::invalid_argument("the parameter '" + symbols_->symbols()[i] + "' is 0, and the theory divides by it");
  }

  std::size_t symbol_count() const { return values_.size(); }
  // The coordinates' names: the angles, then the momenta, in pair order.
  const std::array<std::string, 2 * P>& coordinate_names() const { return coordinate_names_; }

  // Newton's chart: the state with the chart's coordinates in place of their momenta (a
  // std::domain_error naming the coordinate where its value is not real), and back; the
  // identity for a model without a [chart].
  std::array<T, 2 * P> to_chart(const std::array<T, 2 * P>& x) const {
    std::array<T, 2 * P> u = x;
    if (chart_.empty()) return u;
    std::vector<T> s(values_.size());
    symbols(x, s);
    for (const ChartEntry& c : chart_) {
      const T v = c.value(std::span<const T>(s));
      using std::isfinite;
      if (!isfinite(v))
        throw std::domain_error("the chart coordinate " + c.name + " = " + c.value.text() + " is not a real number at this state");
      u[P + c.pair] = v;
    }
    return u;
  }
  std::array<T, 2 * P> from_chart(const std::array<T, 2 * P>& u) const {
    std::array<T, 2 * P> x = u;
    if (chart_.empty()) return x;
    // The inverses use the momenta the chart keeps, the parameters and the chart's coordinates.
    std::vector<T> v(values_);
    v.resize(values_.size() + chart_.size(), T(0));
    for (std::size_t k = 0; k < P; ++k) v[momentum_symbol_[k]] = u[P + k];
    for (std::size_t c = 0; c < chart_.size(); ++c) v[values_.size() + c] = u[P + chart_[c].pair];
    for (const ChartEntry& c : chart_) x[P + c.pair] = c.inverse(std::span<const T>(v));
    return x;
  }
  // The central difference's step in u_j: ∛ε·max(1, |u_j|), which balances truncation and
  // rounding for a coordinate of order one.
  T chart_step(std::size_t j, const std::array<T, 2 * P>& u) const {
    using std::abs, std::cbrt;
    return cbrt(std::numeric_limits<T>::epsilon()) * std::max(T(1), T(abs(u[j])));
  }

  void symbols(const std::array<T, 2 * P>& x, std::span<T> out) const {
    using std::isfinite;
    for (std::size_t k = 0; k < 2 * P; ++k)
      if (!isfinite(x[k])) throw std::domain_error(coordinate_names_[k] + " is not finite");
    std::copy(values_.begin(), values_.end(), out.begin());
    for (std::size_t k = 0; k < P; ++k) out[momentum_symbol_[k]] = x[P + k];
    // In declaration order: a formula uses only the state functions before it.
    for (const auto& [index, formula] : state_functions_) {
      const T v = formula(std::span<const T>(out.data(), out.size()));
      if (!isfinite(v))
        throw std::domain_error(symbols_->symbols()[index] + " = " + formula.text() + " is not a real number at this state");
      out[index] = v;
    }
    for (std::size_t i = 0; i < divisors_.size() && i < out.size(); ++i)
      if (divisors_[i] && out[i] == T(0))
        throw std::domain_error(symbols_->symbols()[i] + " is 0 at this state, and the theory divides by it");
  }

 private:
  static std::string list(const char* lead, const std::vector<std::string>& names) {
    if (names.empty()) return " (it has none)";
    std::string s = std::string(" (") + lead;
    for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
    return s + ")";
  }

  SymbolSetPtr symbols_;
  std::vector<bool> divisors_;
  std::array<std::string, 2 * P> coordinate_names_;
  std::array<std::size_t, P> momentum_symbol_{};
  std::vector<T> values_;  // the parameters' values; the other entries are filled per state
  std::vector<std::pair<std::size_t, Formula>> state_functions_;
  struct ChartEntry {
    std::size_t pair;  // the canonical pair whose momentum it replaces
    std::string name;
    Formula value, inverse;
  };
  std::vector<ChartEntry> chart_;
};

}  // namespace deprit
