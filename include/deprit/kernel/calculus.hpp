// Calculus on Poisson series: partial derivatives (with the chain rule through state
// functions), the Poisson bracket of declared canonical pairs, averages and
// antiderivatives over an angle.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "deprit/kernel/series.hpp"

namespace deprit {

struct CanonicalPair {
  std::size_t angle;     // index into the angle list (coordinate q)
  std::size_t momentum;  // index into the symbol list (conjugate momentum p)
};

// The phase space a family of series lives on: its canonical pairs (q, p) and its state
// functions — symbols that stand for functions of the momenta, such as cos J = N/M, given
// by their partial derivatives (the paper's (3.3)). Only momenta are differentiated
// through state functions; parameters are constants.
class PhaseSpace {
 public:
  // pairs: (angle name, momentum name).
  PhaseSpace(SymbolSetPtr symbols, const std::vector<std::pair<std::string, std::string>>& pairs);

  // Declares `symbol` a function of the momenta with ∂symbol/∂momentum = derivative for
  // each listed momentum (the others are zero); a derivative that depends on the angles is
  // std::invalid_argument. For a circle pair (c, s) both must be declared, and
  // c ∂c/∂p + s ∂s/∂p = 0 (the derivative of c² + s² = 1) is checked exactly once both are
  // known: std::invalid_argument if it fails.
  void declare_state_function(std::string_view symbol, const std::vector<std::pair<std::string, Series>>& derivatives);

  const SymbolSetPtr& symbols() const noexcept { return symbols_; }
  const std::vector<CanonicalPair>& pairs() const noexcept { return pairs_; }
  // ∂(state function)/∂(momentum), or nullptr when zero / not a state function.
  const Series* state_derivative(std::size_t symbol, std::size_t momentum) const noexcept;

 private:
  struct StateFunction {
    std::size_t symbol;
    std::vector<std::pair<std::size_t, Series>> derivatives;  // (momentum, ∂/∂momentum)
  };
  SymbolSetPtr symbols_;
  std::vector<CanonicalPair> pairs_;
  std::vector<StateFunction> state_functions_;
};

// ∂f/∂θ for angle index `angle`.
Series partial_angle(const Series& f, std::size_t angle);
// ∂f/∂x treating every symbol as independent (no chain rule).
Series partial_symbol(const Series& f, std::size_t symbol);
// ∂f/∂p for a momentum p, with the chain rule through the state functions.
Series partial_momentum(const Series& f, std::size_t momentum, const PhaseSpace& space);
// {f, g} = Σ (∂f/∂q ∂g/∂p − ∂f/∂p ∂g/∂q) over the canonical pairs. With this sign the
// Lie derivative of Deprit's method is L_W f = {f, W}.
Series poisson_bracket(const Series& f, const Series& g, const PhaseSpace& space);

// The partial derivatives of one series along the canonical pairs, each computed on first
// use and kept: a series that enters many brackets (a generator term, an entry of Deprit's
// triangle) is differentiated once. Holds its own copy of the series.
// Its derivatives are computed on first use, once even when several threads ask at once.
class Gradient {
 public:
  Gradient(Series f, const PhaseSpace& space);
  const Series& series() const noexcept { return f_; }
  // Gives up the function (and drops its derivatives), for a change in place.
  Series release() && noexcept { return std::move(f_); }
  const Series& dq(std::size_t pair) const;  // ∂f/∂q of space.pairs()[pair]
  const Series& dp(std::size_t pair) const;  // ∂f/∂p, with the chain rule
 private:
  Series f_;
  const PhaseSpace* space_;
  mutable std::vector<std::optional<Series>> dq_, dp_;
  std::unique_ptr<std::once_flag[]> once_;  // dq of pair k: once_[2k]; dp: once_[2k + 1]
};

// Σ factor_k {f_k, g_k} over gradients, all products accumulated in one pass.
struct GradientBracket {
  const Gradient* f;
  const Gradient* g;
  Rational factor;
};
Series bracket_sum(std::span<const GradientBracket> terms, const PhaseSpace& space);

// Σ factor_k {f_k, g_k}, with all the products accumulated in one pass: the shape of a
// step of Deprit's recursion.
struct BracketTerm {
  const Series* f;
  const Series* g;
  Rational factor;
};
Series bracket_sum(std::span<const BracketTerm> terms, const PhaseSpace& space);

// The average over one angle: the terms free of it.
Series average_over(const Series& f, std::size_t angle);
// Whether some term of f has the angle in its argument (∂f/∂angle ≠ 0), without forming
// the derivative.
bool depends_on_angle(const Series& f, std::size_t angle);
// f minus its average over the angle.
Series periodic_part(const Series& f, std::size_t angle);
// The antiderivative over one angle of a series with zero average over it, itself with
// zero average; std::domain_error naming the angle if the average is not zero. f is
// transformed in place when passed as a temporary.
Series antiderivative(Series f, std::size_t angle);

}  // namespace deprit
