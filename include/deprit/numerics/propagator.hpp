// Propagation with an averaged theory of P canonical pairs: the osculating state → the mean
// state at the epoch through every stage's inverse transformation, refined by Newton's
// method on the direct ones; the mean angles move along the secular frequencies; the
// osculating state at a time t comes back through the direct transformations.
//
// A state is a CanonicalState<T, P>: the angles q₁ … q_P, then the momenta p₁ … p_P, in
// the problem's canonical-pair order. Two policies make the propagator generic:
//
// * Coordinates, the problem's side (PropagationCoordinates):
//     std::size_t symbol_count() const;
//     void symbols(const CanonicalState<T, P>& x, std::span<T> out) const;
//   the values of the series' symbols at a state, in the symbol order of the series,
//   throwing std::domain_error with a clear message for a state outside the theory's domain.
//   Optionally (detected)
//     void check(const CanonicalState<T, P>& x) const;   // the domain check alone
//   which the propagator calls where it needs no symbols,
//     void symbols_in_domain(const CanonicalState<T, P>& x, std::span<T> out) const;
//   the same values without the check, for a state known to be inside (CompiledRates: an
//   integrator checks the domain before it asks for the rates), and a Newton chart
//     std::array<T, 2P> to_chart(const CanonicalState<T, P>&) const;
//     CanonicalState<T, P> from_chart(const std::array<T, 2P>&) const;
//     T chart_step(std::size_t j, const std::array<T, 2P>& u) const;  // the difference step in u_j
//   in which the mean state is solved for: coordinates u whose difference steps cannot
//   leave the domain where the state's own coordinates could. Without one the chart is the
//   identity, with step ∛ε·max(1, |u_j|).
//
// * Evaluator, the theory's side (TheoryEvaluator; theory_evaluator.hpp has the interpreted
//   and the compiled ones):
//     int stages() const;
//     std::array<T, 2P> delta(int stage, bool direct, std::span<const T> symbols,
//                             const std::array<T, P>& angles) const;  // Δ of the coordinates
//     std::array<T, P> frequencies(std::span<const T> symbols, const std::array<T, P>& angles) const;
//   the frequencies dq_i/dt = n_<q_i> in pair order, and optionally
//     static constexpr std::size_t symbol_count = N;  // with delta and frequencies also
//                                                     // taking const std::array<T, N>&
//   for an evaluator of a fixed number of symbols (a compiled module): the propagator then
//   keeps the symbols in that array and hands it over as it is (a copy of them into the
//   module's array, read back at once, cost 5 % of a state in store-forwarding stalls), and
//     using FixedDelta = …;   // callable as FixedDelta(angles) -> std::array<T, 2P>
//     std::optional<FixedDelta> fixed_delta(int stage, bool direct, std::span<const T> symbols) const;
//   Δ at fixed symbols as a function of the angles alone: along a trajectory the mean
//   momenta are constant, so the last stage's direct transformation — the first applied to
//   the mean state — has its coefficients computed once, in the constructor.
//
// The stages are numbered 1 … S in the order of the averaging: the inverse transformations
// are applied stage 1 first, the direct ones stage S first. A state a transformation made
// that is outside the domain is reported as kLeavesDomain, not as the user's error; every
// non-finite value is a std::domain_error, never a silent NaN.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <concepts>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "deprit/kernel/key.hpp"

namespace deprit {

// The angles q₁ … q_P, then the momenta p₁ … p_P, in canonical-pair order.
template <class T, std::size_t P>
using CanonicalState = std::array<T, 2 * P>;

enum class MeanMethod {
  newton,  // invert the truncated direct transformations numerically (the default)
  series,  // evaluate the truncated inverse series
};
enum class TheoryTerms {
  secular,  // the mean state moving along the secular frequencies
  full,     // plus the periodic terms of every transformation
};

// What a transformation computed, as opposed to the user's state: a domain failure there is
// the theory's, and naming the coordinate would blame an input value that is fine.
inline constexpr const char* kLeavesDomain = "the theory's transformation leaves its domain at this input";

template <class C, class T, std::size_t P>
concept PropagationCoordinates = requires(const C& c, const CanonicalState<T, P>& x, std::span<T> out) {
  { c.symbol_count() } -> std::convertible_to<std::size_t>;
  c.symbols(x, out);
};

template <class C, class T, std::size_t P>
concept HasDomainCheck = requires(const C& c, const CanonicalState<T, P>& x) { c.check(x); };

template <class C, class T, std::size_t P>
concept HasSymbolsInDomain = requires(const C& c, const CanonicalState<T, P>& x, std::span<T> out) {
  c.symbols_in_domain(x, out);
};

template <class C, class T, std::size_t P>
concept HasNewtonChart = requires(const C& c, const CanonicalState<T, P>& x, const std::array<T, 2 * P>& u,
                                  std::size_t j) {
  { c.to_chart(x) } -> std::same_as<std::array<T, 2 * P>>;
  { c.from_chart(u) } -> std::same_as<CanonicalState<T, P>>;
  { c.chart_step(j, u) } -> std::convertible_to<T>;
};

template <class E, class T, std::size_t P>
concept TheoryEvaluator = requires(const E& e, int stage, bool direct, std::span<const T> s, const std::array<T, P>& a) {
  { e.stages() } -> std::convertible_to<int>;
  { e.delta(stage, direct, s, a) } -> std::same_as<std::array<T, 2 * P>>;
  { e.frequencies(s, a) } -> std::same_as<std::array<T, P>>;
};

template <class E, class T, std::size_t P>
concept HasFixedDelta = requires(const E& e, std::span<const T> s, const std::array<T, P>& a) {
  typename E::FixedDelta;
  { e.fixed_delta(1, true, s) } -> std::same_as<std::optional<typename E::FixedDelta>>;
  { (*e.fixed_delta(1, true, s))(a) } -> std::same_as<std::array<T, 2 * P>>;
};

namespace detail {
struct NoFixedDelta {};
template <class E, class T, std::size_t P>
struct FixedDeltaOf {
  using type = NoFixedDelta;
};
template <class E, class T, std::size_t P>
  requires HasFixedDelta<E, T, P>
struct FixedDeltaOf<E, T, P> {
  using type = typename E::FixedDelta;
};

// Out of line, so that the checks of the inner loops stay small enough to inline.
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_domain_error(const char* what) {
  throw std::domain_error(what);
}

// How many symbols an evaluator takes: exactly E::symbol_count, or any number up to
// kMaxSymbols.
template <class E>
struct SymbolCapacity {
  static constexpr bool exact = false;
  static constexpr std::size_t value = kMaxSymbols;
};
template <class E>
  requires requires { { E::symbol_count } -> std::convertible_to<std::size_t>; }
struct SymbolCapacity<E> {
  static constexpr bool exact = true;
  static constexpr std::size_t value = E::symbol_count;
};

// The symbols' values at one state, on the stack.
template <class T, std::size_t N>
struct SymbolValues {
  std::array<T, N> values;
  std::size_t count = 0;
  std::span<T> span() { return {values.data(), count}; }
  std::span<const T> view() const { return {values.data(), count}; }
};
}  // namespace detail

template <class T, class Evaluator, class Coordinates, std::size_t P>
  requires TheoryEvaluator<Evaluator, T, P> && PropagationCoordinates<Coordinates, T, P>
class Propagator {
 public:
  using State = CanonicalState<T, P>;
  using Chart = std::array<T, 2 * P>;

 private:
  using Capacity = detail::SymbolCapacity<Evaluator>;
  using Symbols = detail::SymbolValues<T, Capacity::value>;

 public:
  // The osculating state at t = 0. Throws std::domain_error: the Coordinates' own message
  // for a state outside the domain, kLeavesDomain when a transformation leaves it, and
  // Newton's failures; std::invalid_argument for a theory without stages, or a number of
  // symbols the theory does not take (more than kMaxSymbols, or not its symbol_count).
  Propagator(Evaluator theory, Coordinates coordinates, const State& osculating, MeanMethod method = MeanMethod::newton)
      : theory_(std::move(theory)), coordinates_(std::move(coordinates)), osculating_(osculating) {
    stages_ = theory_.stages();
    if (stages_ < 1) throw std::invalid_argument("the theory has no transformation stages");
    count_ = coordinates_.symbol_count();
    if (Capacity::exact ? count_ != Capacity::value : count_ > Capacity::value)
      throw std::invalid_argument("the problem has " + std::to_string(count_) + " symbols; the theory takes " +
                                  (Capacity::exact ? "" : "at most ") + std::to_string(Capacity::value));
    {
      Symbols s{};
      s.count = count_;
      coordinates_.symbols(osculating_, s.span());  // the user's state: its own message
    }
    // Osculating → mean through every inverse series: the method `series`, and Newton's start.
    mean_ = osculating_;
    for (int stage = 1; stage <= stages_; ++stage) mean_ = apply(stage, false, mean_);
    if (method == MeanMethod::newton) mean_ = invert_direct(mean_);
    const auto s = transformed_symbols(mean_);
    if constexpr (Capacity::exact) frequencies_ = theory_.frequencies(s.values, angles(mean_));
    else frequencies_ = theory_.frequencies(s.view(), angles(mean_));
    for (const T& f : frequencies_)
      if (!finite(f)) throw std::domain_error("the secular frequencies are not finite at the mean state");
    if constexpr (HasFixedDelta<Evaluator, T, P>) last_ = theory_.fixed_delta(stages_, true, s.view());
  }

  const State& mean() const { return mean_; }
  const State& osculating_at_epoch() const { return osculating_; }
  // dq_i/dt = n_<q_i> at the mean state, in pair order.
  const std::array<T, P>& frequencies() const { return frequencies_; }
  const Evaluator& theory() const { return theory_; }
  const Coordinates& coordinates() const { return coordinates_; }
  int stages() const { return stages_; }
  int newton_iterations() const { return iterations_; }

  // The mean state at time t: the angles moved along the frequencies. std::domain_error
  // if it is not finite.
  State mean_at(const T& t) const {
    const State m = moved(t);
    require_finite(m, kMeanNotFinite);
    return m;
  }
  // The state at time t: the mean state (secular) or the osculating one (full).
  State state(const T& t, TheoryTerms terms = TheoryTerms::full) const {
    const State m = moved(t);
    if (terms == TheoryTerms::secular) {
      require_finite(m, kMeanNotFinite);
      return m;
    }
    // Full: a non-finite m fails the domain check of the first transformation, or reaches
    // its result, which is checked.
    if constexpr (HasFixedDelta<Evaluator, T, P>) {
      // m has the momenta of mean_: the last stage's coefficients at them are last_'s, and
      // the result is that of direct(m) to the bit.
      if (last_) {
        check_transformed(m);
        const auto d = (*last_)(angles(m));
        State x = m;
        for (std::size_t i = 0; i < 2 * P; ++i) x[i] += d[i];
        for (int stage = stages_ - 1; stage >= 1; --stage) x = apply(stage, true, x);
        require_finite(x, kLeavesDomain);
        return x;
      }
    }
    return direct(m);
  }

  // Mean → osculating through every direct transformation, stage S first.
  State direct(const State& mean) const {
    State x = mean;
    for (int stage = stages_; stage >= 1; --stage) x = apply(stage, true, x);
    require_finite(x, kLeavesDomain);
    return x;
  }

 private:
  static constexpr const char* kMeanNotFinite = "the mean state is not finite at this time";

  State moved(const T& t) const {
    State m = mean_;
    for (std::size_t i = 0; i < P; ++i) m[i] += frequencies_[i] * t;
    return m;
  }
  static bool finite(const T& v) {
    using std::isfinite;
    return isfinite(v);
  }
  static void require_finite(const State& x, const char* message) {
    for (const T& v : x)
      if (!finite(v)) [[unlikely]] detail::throw_domain_error(message);
  }
  static std::array<T, P> angles(const State& x) {
    std::array<T, P> a;
    for (std::size_t i = 0; i < P; ++i) a[i] = x[i];
    return a;
  }

  // The symbols at a state a transformation made: a domain failure there is the theory's.
  Symbols transformed_symbols(const State& x) const {
    Symbols s;
    s.count = count_;
    try {
      coordinates_.symbols(x, s.span());
    } catch (const std::domain_error&) {
      throw std::domain_error(kLeavesDomain);
    }
    return s;
  }
  void check_transformed(const State& x) const {
    if constexpr (HasDomainCheck<Coordinates, T, P>) {
      try {
        coordinates_.check(x);
      } catch (const std::domain_error&) {
        throw std::domain_error(kLeavesDomain);
      }
    } else {
      static_cast<void>(transformed_symbols(x));
    }
  }

  // x is the checked input or what a transformation made of it.
  State apply(int stage, bool direct, const State& x) const {
    const auto s = transformed_symbols(x);
    std::array<T, 2 * P> d;
    if constexpr (Capacity::exact) d = theory_.delta(stage, direct, s.values, angles(x));
    else d = theory_.delta(stage, direct, s.view(), angles(x));
    State y = x;
    for (std::size_t i = 0; i < 2 * P; ++i) y[i] += d[i];
    return y;
  }

  Chart to_chart(const State& x) const {
    if constexpr (HasNewtonChart<Coordinates, T, P>) return coordinates_.to_chart(x);
    else return x;
  }
  State from_chart(const Chart& u) const {
    if constexpr (HasNewtonChart<Coordinates, T, P>) return coordinates_.from_chart(u);
    else return u;
  }
  T chart_step(std::size_t j, const Chart& u) const {
    if constexpr (HasNewtonChart<Coordinates, T, P>) {
      return coordinates_.chart_step(j, u);
    } else {
      using std::abs;
      using std::cbrt;
      return cbrt(std::numeric_limits<T>::epsilon()) * std::max(T(1), T(abs(u[j])));
    }
  }

  // Newton's method on direct(mean) = osculating in the chart's coordinates, with a
  // central-difference Jacobian: the propagator evaluated at the epoch then returns the
  // osculating state to rounding.
  //
  // Near the edge of the domain a difference step or a Newton step may leave it: the
  // difference step is then shortened (down to 8⁻⁸ of it; one-sided where no central one
  // fits) and the Newton step halved, so that the iteration stays inside; a chart whose
  // steps cannot leave the domain (HasNewtonChart) is the better cure.
  State invert_direct(const State& guess) {
    using std::abs;
    constexpr std::size_t n = 2 * P;
    const T eps = std::numeric_limits<T>::epsilon();
    const State& target = osculating_;
    auto residual = [&](const Chart& u) {
      auto r = direct(from_chart(u));
      for (std::size_t i = 0; i < n; ++i) r[i] -= target[i];
      return r;
    };
    auto residual_inside = [&](const Chart& u) -> std::optional<Chart> {
      try {
        return residual(u);
      } catch (const std::domain_error&) {
        return std::nullopt;
      }
    };
    auto size_of = [](const Chart& r) {
      T size(0);
      for (const T& v : r) size = std::max(size, T(abs(v)));
      return size;
    };
    T scale(0);
    for (const T& v : target) scale = std::max(scale, T(abs(v)));
    Chart u;
    try {
      u = to_chart(guess);
    } catch (const std::domain_error&) {
      throw std::domain_error(kLeavesDomain);
    }
    Chart r = residual(u);
    T size = size_of(r);
    for (iterations_ = 0; iterations_ < 30; ++iterations_) {
      if (size <= 8 * eps * scale) return from_chart(u);
      std::array<std::array<T, n + 1>, n> a;  // [Jacobian | −r]
      for (std::size_t j = 0; j < n; ++j) {
        T h = chart_step(j, u);
        std::optional<Chart> up, down, one_side;  // one_side: the first step with one side inside
        T one_side_h(0);
        for (int shortened = 0;; ++shortened) {
          Chart u_up = u, u_down = u;
          u_up[j] += h;
          u_down[j] -= h;
          up = residual_inside(u_up);
          down = residual_inside(u_down);
          if (up && down) break;
          if (!one_side && (up || down)) {
            one_side = up ? up : down;
            one_side_h = up ? h : -h;
          }
          if (shortened == 8) break;
          h /= 8;
        }
        if (up && down) {
          for (std::size_t i = 0; i < n; ++i) a[i][j] = ((*up)[i] - (*down)[i]) / (2 * h);
        } else {
          // One-sided at the longest step that had a side inside: a shorter one would
          // difference rounding errors.
          if (!one_side) throw std::domain_error(kLeavesDomain);
          for (std::size_t i = 0; i < n; ++i) a[i][j] = ((*one_side)[i] - r[i]) / one_side_h;
        }
      }
      for (std::size_t i = 0; i < n; ++i) a[i][n] = -r[i];
      auto step = solve(a);
      for (int halved = 0;; ++halved) {
        Chart next = u;
        for (std::size_t i = 0; i < n; ++i) next[i] += step[i];
        if (auto rn = residual_inside(next)) {
          u = next;
          r = *rn;
          size = size_of(r);
          break;
        }
        if (halved == 30) throw std::domain_error(kLeavesDomain);
        for (T& v : step) v /= 2;
      }
    }
    throw std::domain_error("mean elements: Newton's iteration did not converge (residual " + short_number(size) +
                            " after 30 iterations, against " + short_number(8 * eps * scale) + ")");
  }
  static std::string short_number(const T& v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2g", static_cast<double>(v));
    return text;
  }

  // Gaussian elimination with partial pivoting on a 2P × 2P system [A | b].
  static Chart solve(std::array<std::array<T, 2 * P + 1>, 2 * P> a) {
    using std::abs;
    constexpr std::size_t n = 2 * P;
    for (std::size_t c = 0; c < n; ++c) {
      std::size_t pivot = c;
      for (std::size_t r = c + 1; r < n; ++r)
        if (abs(a[r][c]) > abs(a[pivot][c])) pivot = r;
      if (a[pivot][c] == T(0) || !finite(a[pivot][c])) throw std::domain_error("mean elements: singular Jacobian");
      std::swap(a[c], a[pivot]);
      for (std::size_t r = c + 1; r < n; ++r) {
        const T f = a[r][c] / a[c][c];
        for (std::size_t k = c; k < n + 1; ++k) a[r][k] -= f * a[c][k];
      }
    }
    Chart x;
    for (std::size_t c = n; c-- > 0;) {
      T v = a[c][n];
      for (std::size_t k = c + 1; k < n; ++k) v -= a[c][k] * x[k];
      x[c] = v / a[c][c];
    }
    return x;
  }

  Evaluator theory_;
  Coordinates coordinates_;
  State osculating_;
  State mean_{};
  std::array<T, P> frequencies_{};
  int stages_ = 0;
  std::size_t count_ = 0;
  std::optional<typename detail::FixedDeltaOf<Evaluator, T, P>::type> last_;  // Δ_S at the mean momenta
  int iterations_ = 0;
};

}  // namespace deprit
