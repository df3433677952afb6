// Attitude propagation with the double-averaged theory: osculating Andoyer elements →
// mean (double-averaged) elements at the epoch, linear motion along the secular
// frequencies (3.8), and back to osculating elements through the direct transformation
// equations of both Lie transforms — the generic Propagator (numerics/propagator.hpp) on
// the attitude model's coordinates and layout.
//
// The theory is reached through an Evaluator, so that the same propagator runs on the
// compiled C++ module (attitude::CompiledTheory, fast) or on the series themselves
// (attitude::InterpretedTheory, any order, no compilation).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/model/attitude_state.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"
#include "deprit/numerics/theory_layout.hpp"

namespace deprit {

// The attitude model's Coordinates for the generic propagator: canonical states
// (ℓ, μ, ν, L, M, N), the symbols (3.3) at fixed physical parameters, the domain of
// check_andoyer, and Newton's chart (ℓ, μ, ν, I, M, J): a difference step in N or L could
// cross |N| = M near J = 0 (test1 has J = 10⁻³), a step in the inclination cannot.
template <class T>
class AttitudeCoordinates {
 public:
  using State = CanonicalState<T, 3>;

  explicit AttitudeCoordinates(const AttitudeParameters<T>& p) : p_(p) {
    using std::isfinite;
    parameters_finite_ = isfinite(p.a1) && isfinite(p.a3) && isfinite(p.n) && isfinite(p.kappa);
  }

  const AttitudeParameters<T>& parameters() const { return p_; }
  static constexpr std::size_t symbol_count() { return kAttitudeSymbols; }
  // check_andoyer.
  void check(const State& x) const {
    if (!inside(x)) check_andoyer(AndoyerState<T>::from_array(x), p_);
  }
  void symbols(const State& x, std::span<T> out) const {
    check(x);
    symbols_in_domain(x, out);
  }
  void symbols_in_domain(const State& x, std::span<T> out) const {
    andoyer_symbols(AndoyerState<T>::from_array(x), p_, out);
  }

  std::array<T, 6> to_chart(const State& x) const {
    using std::acos;
    return {x[0], x[1], x[2], acos(x[3] / x[4]), x[4], acos(x[5] / x[4])};
  }
  State from_chart(const std::array<T, 6>& u) const {
    using std::cos;
    return {u[0], u[1], u[2], u[4] * cos(u[3]), u[4], u[4] * cos(u[5])};
  }
  T chart_step(std::size_t j, const std::array<T, 6>& u) const {
    using std::abs;
    using std::cbrt;
    // Inclinations: a step well inside (0, π) whatever their size.
    return cbrt(std::numeric_limits<T>::epsilon()) *
           (j == 3 || j == 5 ? std::min(T(1), T(abs(u[j]))) : std::max(T(1), T(abs(u[j]))));
  }

 private:
  // The conditions of check_andoyer, all true (its messages come from check_andoyer itself).
  bool inside(const State& x) const {
    using std::abs;
    using std::isfinite;
    for (const T& v : x)
      if (!isfinite(v)) return false;
    return parameters_finite_ && x[4] > 0 && abs(x[3]) < x[4] && abs(x[5]) < x[4];
  }

  AttitudeParameters<T> p_;
  bool parameters_finite_ = false;
};

namespace attitude {

// The attitude theory's layout: pairs (ell, L), (mu, M), (nu, N); two stages, μ then ℓ.
inline const TheoryLayout& theory_layout() {
  static const TheoryLayout layout{{"ell", "mu", "nu"}, {"L", "M", "N"}, 2, {"ell", "mu", "nu"}};
  return layout;
}

// The generic evaluators on the attitude layout.
template <class T>
class InterpretedTheory : public deprit::InterpretedTheory<T, 3> {
 public:
  explicit InterpretedTheory(const SeriesDocument& theory) : deprit::InterpretedTheory<T, 3>(theory, theory_layout()) {}
};
template <class T>
InterpretedTheory<T> interpreted_theory(const SeriesDocument& theory) {
  return InterpretedTheory<T>(theory);
}

template <class Module, class T, CompiledPath path = CompiledPath::straight_line>
class CompiledTheory : public deprit::CompiledTheory<Module, T, 3, path> {
 public:
  CompiledTheory() : deprit::CompiledTheory<Module, T, 3, path>(theory_layout()) {}
};

// rate_ell … rate_N at fixed physical parameters.
template <class Module, CompiledPath path = CompiledPath::straight_line>
class CompiledRates : public deprit::CompiledRates<Module, 3, AttitudeCoordinates<double>, path> {
 public:
  explicit CompiledRates(const AttitudeParameters<double>& p)
      : deprit::CompiledRates<Module, 3, AttitudeCoordinates<double>, path>(theory_layout(),
                                                                            AttitudeCoordinates<double>(p)) {}
};

}  // namespace attitude

template <class T, class Evaluator>
class AttitudePropagator {
 public:
  using Generic = Propagator<T, Evaluator, AttitudeCoordinates<T>, 3>;

  // The osculating state at t = 0. Throws std::domain_error (see check_andoyer), also
  // when a transformation leaves the domain or Newton's iteration does not converge.
  AttitudePropagator(Evaluator theory, const AttitudeParameters<T>& parameters, const AndoyerState<T>& osculating,
                     MeanMethod method = MeanMethod::newton)
      : generic_(std::move(theory), AttitudeCoordinates<T>(parameters), osculating.as_array(), method),
        osculating_(osculating) {
    using std::abs;
    const AttitudeParameters<T>& p = parameters;
    const T ratio = abs(p.n / (p.a1 * osculating.M));
    if (ratio > T(0.1))
      warnings_.push_back("the spin is not fast compared with the orbit (n/(a1 M) = " + std::to_string(double(ratio)) +
                          "): the theory assumes it is");
    mean_ = AndoyerState<T>::from_array(generic_.mean());
    const auto& f = generic_.frequencies();  // pair order: n_ell, n_mu, n_nu
    frequencies_ = {f[1], f[2], f[0]};
  }

  const AndoyerState<T>& mean() const { return mean_; }
  const AndoyerState<T>& osculating_at_epoch() const { return osculating_; }
  // n_μ, n_ν, n_ℓ of (3.9) at the mean elements.
  const std::array<T, 3>& frequencies() const { return frequencies_; }
  const AttitudeParameters<T>& parameters() const { return generic_.coordinates().parameters(); }
  const std::vector<std::string>& warnings() const { return warnings_; }
  int newton_iterations() const { return generic_.newton_iterations(); }
  const Generic& generic() const { return generic_; }

  // The mean elements at time t (3.8).
  AndoyerState<T> mean_at(const T& t) const { return AndoyerState<T>::from_array(generic_.mean_at(t)); }
  // The state at time t: the mean elements (secular) or the osculating ones (full).
  AndoyerState<T> state(const T& t, TheoryTerms terms = TheoryTerms::full) const {
    return AndoyerState<T>::from_array(generic_.state(t, terms));
  }
  // λ = ℓ + n t, the node longitude in the inertial frame.
  T lambda(const AndoyerState<T>& s, const T& t) const { return s.ell + parameters().n * t; }

  // Mean → osculating through both direct transformations.
  AndoyerState<T> direct(const AndoyerState<T>& mean) const {
    return AndoyerState<T>::from_array(generic_.direct(mean.as_array()));
  }

 private:
  Generic generic_;
  AndoyerState<T> osculating_;
  AndoyerState<T> mean_{};
  std::array<T, 3> frequencies_{};
  std::vector<std::string> warnings_;
};

}  // namespace deprit
