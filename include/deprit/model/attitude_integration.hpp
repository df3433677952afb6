// Numerical integration of the attitude model's non-averaged equations of motion (2.10) in
// Andoyer variables: the generic integrator (numerics/integrator.hpp) on the domain
// M > 0, |L| < M, |N| < M, with the phase limit on the fastest trigonometric argument of
// (2.9), 2μ or 2ℓ.
//
// Near J = 0 (test1 has J = 10⁻³) a loose trial step can leave the domain |N| < M, where
// sin J = √(1 − N²/M²) is imaginary and the rates are NaN; such a step is retried with half
// the step, and a state outside the domain is never returned.
#pragma once

#include <array>
#include <stdexcept>
#include <vector>

#include "deprit/model/attitude_state.hpp"
#include "deprit/numerics/integrator.hpp"

namespace deprit {

// The highest multiple of an angle in the trigonometric arguments of (2.9): 2μ, 2ℓ ± 2μ.
inline constexpr int kAttitudeArgumentMultiple = 2;

namespace detail {
struct InAndoyerDomain {
  template <class T>
  bool operator()(const AndoyerVectorOf<T>& x) const {
    return in_andoyer_domain(x);
  }
};
}  // namespace detail

// Rates: callable as rates(const AndoyerVectorOf<T>& x) -> AndoyerVectorOf<T> (dx/dt);
// T is that of the initial state x. Returns the states at the given times (non-decreasing,
// from t = 0); time is carried in T too, so that the sum of the steps lands on each output
// time to T's precision.
template <class Rates, class T>
std::vector<AndoyerVectorOf<T>> integrate_andoyer(const Rates& rates, AndoyerVectorOf<T> x,
                                                  const std::vector<double>& times, const IntegrationOptions& options = {},
                                                  IntegrationStats* stats = nullptr) {
  if (!in_andoyer_domain(x)) throw std::domain_error("initial state outside the Andoyer domain (|L|, |N| < M)");
  return integrate_canonical(rates, detail::InAndoyerDomain{}, x, kAttitudeArgumentMultiple, times, options, stats);
}

// The same motion integrated as its departure from an unperturbed rotation
// (integrate_canonical_split), ω = (ω_ℓ, ω_μ, ω_ν, 0, 0, 0), e.g. the torque-free rates at
// x₀ (κ = 0 in (2.9): −n, a₁M₀, −(a₁ − a₃)N₀). Over 30 periods of test1 μ reaches
// 7 × 10⁴ rad while μ − μ₀ − ω_μ t stays below 0.3 rad and M − M₀ below 10⁻⁸ M: each step
// rounds δ, not the angle, so the round-off that limits integrate_andoyer (an ulp of μ per
// step, 10⁻¹¹ rad in double, accumulated over 3 × 10⁵ steps) falls to an ulp of δ. The
// phase ω t carries one rounding (10⁻¹⁵ rad in long double). The initial rates themselves
// would do for ω, but at J = 10⁻³ their 1/sin J terms put ω_μ 4 × 10⁻⁴ rad/s off the mean
// motion (δμ = 170 rad after 30 periods of test1).
template <class Rates, class T>
std::vector<AndoyerVectorOf<T>> integrate_andoyer_split(const Rates& rates, const AndoyerVectorOf<T>& x0,
                                                        const std::array<T, 3>& angle_rates,
                                                        const std::vector<double>& times,
                                                        const IntegrationOptions& options = {},
                                                        IntegrationStats* stats = nullptr) {
  if (!in_andoyer_domain(x0)) throw std::domain_error("initial state outside the Andoyer domain (|L|, |N| < M)");
  return integrate_canonical_split(rates, detail::InAndoyerDomain{}, x0, angle_rates, kAttitudeArgumentMultiple, times,
                                   options, stats);
}

}  // namespace deprit
