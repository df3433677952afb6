// Attitude propagation with the double-averaged theory: osculating Andoyer elements →
// mean (double-averaged) elements at the epoch, linear motion along the secular
// frequencies (3.8), and back to osculating elements through the direct transformation
// equations of both Lie transforms.
//
// The theory is reached through an Evaluator, so that the same propagator runs on the
// compiled C++ module (CompiledTheory, fast) or on the series themselves
// (InterpretedTheory, any order, no compilation). An Evaluator provides
//   std::array<T, 6> delta(int stage, bool direct, const std::array<T, 11>& symbols,
//                          const std::array<T, 3>& angles) const;   // Δ(ℓ, μ, ν, L, M, N)
//   std::array<T, 3> frequencies(symbols, angles) const;             // n_μ, n_ν, n_ℓ
// with the symbols in the interchange order M, N, L, n, kappa, a1, a3, cI, sI, cJ, sJ, and
// optionally
//   using FixedDelta = …;   // callable as FixedDelta(angles) -> std::array<T, 6>
//   std::optional<FixedDelta> fixed_delta(int stage, bool direct, symbols) const;
// Δ at fixed symbols as a function of the angles alone (CompiledTheory in double): along a
// trajectory the mean momenta are constant, so the second transformation's coefficients
// are computed once, in the constructor.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace deprit {

namespace detail {
template <class Evaluator, class T>
concept HasFixedDelta = requires(const Evaluator& e, const std::array<T, 11>& s, const std::array<T, 3>& a) {
  typename Evaluator::FixedDelta;
  { e.fixed_delta(2, true, s) } -> std::same_as<std::optional<typename Evaluator::FixedDelta>>;
  { (*e.fixed_delta(2, true, s))(a) } -> std::same_as<std::array<T, 6>>;
};
struct NoFixedDelta {};
template <class Evaluator, class T>
struct FixedDeltaOf {
  using type = NoFixedDelta;
};
template <class Evaluator, class T>
  requires HasFixedDelta<Evaluator, T>
struct FixedDeltaOf<Evaluator, T> {
  using type = typename Evaluator::FixedDelta;
};
}  // namespace detail

template <class T>
struct AndoyerState {
  T ell, mu, nu, L, M, N;  // ℓ = λ − n t: the node angle in the orbital rotating frame

  std::array<T, 6> as_array() const { return {ell, mu, nu, L, M, N}; }
  static AndoyerState from_array(const std::array<T, 6>& x) { return {x[0], x[1], x[2], x[3], x[4], x[5]}; }
};

template <class T>
struct AttitudeParameters {
  T a1, a3, n, kappa;  // a₁ = 1/A, a₃ = 1/C, mean motion, κ = −Gm₁(C − A)/(2a³)
};

enum class MeanMethod {
  newton,  // invert the truncated direct transformations numerically (the default)
  series,  // evaluate the truncated inverse series
};
enum class TheoryTerms {
  secular,  // the mean elements moving along the secular frequencies
  full,     // plus the periodic terms of both transformations
};

// Throws std::domain_error for a state the theory cannot take: a non-finite value, M ≤ 0,
// or sin I = 0 or sin J = 0 (|L| ≥ M or |N| ≥ M), where Andoyer variables are singular.
template <class T>
void check_andoyer(const AndoyerState<T>& s, const AttitudeParameters<T>& p) {
  using std::abs;
  using std::isfinite;
  const std::array<std::pair<const char*, T>, 10> values = {{{"ell", s.ell}, {"mu", s.mu}, {"nu", s.nu}, {"L", s.L},
                                                              {"M", s.M}, {"N", s.N}, {"a1", p.a1}, {"a3", p.a3},
                                                              {"n", p.n}, {"kappa", p.kappa}}};
  for (const auto& [name, v] : values)
    if (!isfinite(v)) throw std::domain_error(std::string(name) + " is not finite");
  if (!(s.M > 0)) throw std::domain_error("M must be positive");
  if (!(abs(s.L) < s.M)) throw std::domain_error("sin I = 0 (|L| >= M): Andoyer variables are singular there");
  if (!(abs(s.N) < s.M)) throw std::domain_error("sin J = 0 (|N| >= M): Andoyer variables are singular there");
}

// The series' symbols at a state: M, N, L, n, kappa, a1, a3, cI, sI, cJ, sJ.
template <class T>
std::array<T, 11> andoyer_symbols(const AndoyerState<T>& s, const AttitudeParameters<T>& p) {
  using std::sqrt;
  const T cI = s.L / s.M, cJ = s.N / s.M;
  return {s.M, s.N, s.L, p.n, p.kappa, p.a1, p.a3, cI, sqrt(1 - cI * cI), cJ, sqrt(1 - cJ * cJ)};
}

// What a transformation computed, as opposed to the user's state: a failure of check_andoyer
// there is the theory's, and saying "sin I = 0" would blame an input value that is fine.
inline constexpr const char* kLeavesDomain = "the theory's transformation leaves its domain at this input";

template <class T>
void check_transformed(const AndoyerState<T>& s, const AttitudeParameters<T>& p) {
  try {
    check_andoyer(s, p);
  } catch (const std::domain_error&) {
    throw std::domain_error(kLeavesDomain);
  }
}

template <class T, class Evaluator>
class AttitudePropagator {
 public:
  // The osculating state at t = 0. Throws std::domain_error (see check_andoyer), also
  // when a transformation leaves the domain or Newton's iteration does not converge.
  AttitudePropagator(Evaluator theory, const AttitudeParameters<T>& parameters, const AndoyerState<T>& osculating,
                     MeanMethod method = MeanMethod::newton)
      : theory_(std::move(theory)), p_(parameters), osculating_(osculating) {
    using std::abs;
    check_andoyer(osculating, p_);
    const T ratio = abs(p_.n / (p_.a1 * osculating.M));
    if (ratio > T(0.1))
      warnings_.push_back("the spin is not fast compared with the orbit (n/(a1 M) = " + std::to_string(double(ratio)) +
                          "): the theory assumes it is");
    // Osculating → mean through both inverse series: the method `series`, and Newton's start.
    mean_ = apply(2, false, apply(1, false, osculating));
    if (method == MeanMethod::newton) mean_ = invert_direct(mean_);
    const auto f = theory_.frequencies(andoyer_symbols(mean_, p_), angles(mean_));
    frequencies_ = {f[0], f[1], f[2]};
    if constexpr (detail::HasFixedDelta<Evaluator, T>) stage2_ = theory_.fixed_delta(2, true, andoyer_symbols(mean_, p_));
  }

  const AndoyerState<T>& mean() const { return mean_; }
  const AndoyerState<T>& osculating_at_epoch() const { return osculating_; }
  // n_μ, n_ν, n_ℓ of (3.9) at the mean elements.
  const std::array<T, 3>& frequencies() const { return frequencies_; }
  const AttitudeParameters<T>& parameters() const { return p_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  int newton_iterations() const { return iterations_; }

  // The mean elements at time t (3.8).
  AndoyerState<T> mean_at(const T& t) const {
    AndoyerState<T> m = mean_;
    m.mu += frequencies_[0] * t;
    m.nu += frequencies_[1] * t;
    m.ell += frequencies_[2] * t;
    return m;
  }
  // The state at time t: the mean elements (secular) or the osculating ones (full).
  AndoyerState<T> state(const T& t, TheoryTerms terms = TheoryTerms::full) const {
    const AndoyerState<T> m = mean_at(t);
    if (terms == TheoryTerms::secular) return m;
    if constexpr (detail::HasFixedDelta<Evaluator, T>) {
      // m has the momenta of mean_: the second transformation's coefficients at them are
      // stage2_'s, and the result is that of direct(m) to the bit.
      if (stage2_) {
        check_transformed(m, p_);
        const auto d = (*stage2_)(angles(m));
        auto x = m.as_array();
        for (std::size_t i = 0; i < 6; ++i) x[i] += d[i];
        return apply(1, true, AndoyerState<T>::from_array(x));
      }
    }
    return direct(m);
  }
  // λ = ℓ + n t, the node longitude in the inertial frame.
  T lambda(const AndoyerState<T>& s, const T& t) const { return s.ell + p_.n * t; }

  // Mean → osculating through both direct transformations.
  AndoyerState<T> direct(const AndoyerState<T>& mean) const { return apply(1, true, apply(2, true, mean)); }

 private:
  static std::array<T, 3> angles(const AndoyerState<T>& s) { return {s.ell, s.mu, s.nu}; }

  // s is the checked input or what a transformation made of it.
  AndoyerState<T> apply(int stage, bool direct, const AndoyerState<T>& s) const {
    check_transformed(s, p_);
    const auto d = theory_.delta(stage, direct, andoyer_symbols(s, p_), angles(s));
    auto x = s.as_array();
    for (std::size_t i = 0; i < 6; ++i) x[i] += d[i];
    return AndoyerState<T>::from_array(x);
  }

  // Newton's method on direct(mean) = osculating, with a central-difference Jacobian: the
  // propagator evaluated at the epoch then returns the osculating state to rounding. The
  // unknowns are (ℓ, μ, ν, I, M, J): a difference step in N or L could cross |N| = M near
  // J = 0 (test1 has J = 10⁻³), a step in the inclination cannot.
  AndoyerState<T> invert_direct(AndoyerState<T> guess) {
    using std::abs;
    using std::acos;
    using std::cbrt;
    using std::cos;
    const T eps = std::numeric_limits<T>::epsilon();
    const auto target = osculating_.as_array();
    auto to_state = [](const std::array<T, 6>& u) {
      return AndoyerState<T>{u[0], u[1], u[2], u[4] * cos(u[3]), u[4], u[4] * cos(u[5])};
    };
    auto residual = [&](const std::array<T, 6>& u) {
      auto r = direct(to_state(u)).as_array();
      for (std::size_t i = 0; i < 6; ++i) r[i] -= target[i];
      return r;
    };
    T scale(0);
    for (const T& v : target) scale = std::max(scale, T(abs(v)));
    std::array<T, 6> u = {guess.ell, guess.mu, guess.nu, acos(guess.L / guess.M), guess.M, acos(guess.N / guess.M)};
    for (iterations_ = 0; iterations_ < 30; ++iterations_) {
      const auto r = residual(u);
      T size(0);
      for (const T& v : r) size = std::max(size, T(abs(v)));
      if (size <= 8 * eps * scale) return to_state(u);
      std::array<std::array<T, 7>, 6> a;  // [Jacobian | −r]
      for (std::size_t j = 0; j < 6; ++j) {
        // Inclinations: a step well inside (0, π) whatever their size.
        const T h = cbrt(eps) * (j == 3 || j == 5 ? std::min(T(1), T(abs(u[j]))) : std::max(T(1), T(abs(u[j]))));
        auto up = u, down = u;
        up[j] += h;
        down[j] -= h;
        const auto ru = residual(up), rd = residual(down);
        for (std::size_t i = 0; i < 6; ++i) a[i][j] = (ru[i] - rd[i]) / (2 * h);
      }
      for (std::size_t i = 0; i < 6; ++i) a[i][6] = -r[i];
      const auto step = solve(a);
      for (std::size_t i = 0; i < 6; ++i) u[i] += step[i];
    }
    throw std::domain_error("mean elements: Newton's iteration did not converge");
  }

  // Gaussian elimination with partial pivoting on a 6×6 system [A | b].
  static std::array<T, 6> solve(std::array<std::array<T, 7>, 6> a) {
    using std::abs;
    for (std::size_t c = 0; c < 6; ++c) {
      std::size_t pivot = c;
      for (std::size_t r = c + 1; r < 6; ++r)
        if (abs(a[r][c]) > abs(a[pivot][c])) pivot = r;
      if (a[pivot][c] == T(0)) throw std::domain_error("mean elements: singular Jacobian");
      std::swap(a[c], a[pivot]);
      for (std::size_t r = c + 1; r < 6; ++r) {
        const T f = a[r][c] / a[c][c];
        for (std::size_t k = c; k < 7; ++k) a[r][k] -= f * a[c][k];
      }
    }
    std::array<T, 6> x;
    for (std::size_t c = 6; c-- > 0;) {
      T v = a[c][6];
      for (std::size_t k = c + 1; k < 6; ++k) v -= a[c][k] * x[k];
      x[c] = v / a[c][c];
    }
    return x;
  }

  Evaluator theory_;
  AttitudeParameters<T> p_;
  AndoyerState<T> osculating_;
  AndoyerState<T> mean_{};
  std::array<T, 3> frequencies_{};
  std::optional<typename detail::FixedDeltaOf<Evaluator, T>::type> stage2_;  // Δ₂ at the mean momenta
  std::vector<std::string> warnings_;
  int iterations_ = 0;
};

}  // namespace deprit
