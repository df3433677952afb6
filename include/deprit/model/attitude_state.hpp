// The attitude model's state for propagation: the Andoyer variables (ℓ, μ, ν, L, M, N) of
// the paper's Section 2 and the physical parameters, their domain, and the values of the
// series' symbols (3.3) at a state.
#pragma once

#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

namespace deprit {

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

// ℓ, μ, ν, L, M, N in a floating type T: double, or a Boost.Multiprecision float — the
// canonical state of the attitude model, the angles then the momenta of the pairs
// (ℓ, L), (μ, M), (ν, N).
template <class T>
using AndoyerVectorOf = std::array<T, 6>;
using AndoyerVector = AndoyerVectorOf<double>;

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

// Whether a state (ℓ, μ, ν, L, M, N) is finite and inside the domain M > 0, |L| < M, |N| < M.
template <class T>
bool in_andoyer_domain(const AndoyerVectorOf<T>& x) {
  using std::abs;
  using std::isfinite;
  for (const T& v : x)
    if (!isfinite(v)) return false;
  return x[4] > 0 && abs(x[3]) < x[4] && abs(x[5]) < x[4];
}

// The number of the series' symbols: M, N, L, n, kappa, a1, a3, cI, sI, cJ, sJ.
inline constexpr std::size_t kAttitudeSymbols = 11;

// The series' symbols at a state, in that order, written to out (kAttitudeSymbols values).
template <class T>
void andoyer_symbols(const AndoyerState<T>& s, const AttitudeParameters<T>& p, std::span<T> out) {
  using std::sqrt;
  const T cI = s.L / s.M, cJ = s.N / s.M;
  out[0] = s.M;
  out[1] = s.N;
  out[2] = s.L;
  out[3] = p.n;
  out[4] = p.kappa;
  out[5] = p.a1;
  out[6] = p.a3;
  out[7] = cI;
  out[8] = sqrt(1 - cI * cI);
  out[9] = cJ;
  out[10] = sqrt(1 - cJ * cJ);
}

// The series' symbols at a state: M, N, L, n, kappa, a1, a3, cI, sI, cJ, sJ.
template <class T>
std::array<T, kAttitudeSymbols> andoyer_symbols(const AndoyerState<T>& s, const AttitudeParameters<T>& p) {
  std::array<T, kAttitudeSymbols> v;
  andoyer_symbols(s, p, std::span<T>(v));
  return v;
}

}  // namespace deprit
