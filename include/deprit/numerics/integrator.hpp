// Numerical integration of a problem's non-averaged equations of motion (Hamilton's
// equations, the engine's rate_<coordinate>) on canonical states — the angles q₁ … q_P, then
// the momenta — with Boost.Odeint's adaptive Runge–Kutta–Fehlberg 7(8), in double or in an
// extended floating type (the reference of a comparison with the theory, docs/numerics.md).
//
// Near the edge of a problem's domain a loose trial step can leave it, where the rates are
// NaN (a sine of an inclination √(1 − c²) with |c| > 1, say). Such a step is rejected and
// retried with half the step, like a step whose error estimate is too large; a state
// outside the domain is never returned. The domain is a predicate of the caller's,
// in_domain(x) -> bool.
#pragma once

#include <algorithm>
#include <array>
// GCC 12 misreports a copy of Odeint's Runge–Kutta stepper as a read of uninitialised
// members (-Wmaybe-uninitialized, reported inside Boost's headers).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>
#pragma GCC diagnostic pop
#include <boost/multiprecision/number.hpp>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

// Odeint finds the scalar of a state by following value_type down, but a
// Boost.Multiprecision number names itself as its value_type, so the descent never ends;
// the norm of an array of them is of the element type.
namespace boost::numeric::odeint {
template <class Backend, boost::multiprecision::expression_template_option E, std::size_t N>
struct norm_result_type<std::array<boost::multiprecision::number<Backend, E>, N>, void> {
  using type = boost::multiprecision::number<Backend, E>;
};
}  // namespace boost::numeric::odeint

namespace deprit {

// The angles grow without bound (1 700 rad per orbit for the spin of the paper's attitude
// problem), so the tolerance that controls the accuracy is the absolute one; a relative one
// would loosen as they grow.
// The tolerances are doubles whatever the integration's type: 10⁻²² is representable.
struct IntegrationOptions {
  double absolute_tolerance = 1e-12;
  double relative_tolerance = 0;
  double initial_step = 1.0;  // seconds
  // At most this phase (rad) of the fastest trigonometric argument per step. The
  // unperturbed motion is linear in t, so the embedded error estimate alone lets the steps
  // grow over several turns of the perturbation's arguments and misses their effect; seen
  // as 10⁻⁴ rad errors after one orbit at a 10⁻¹² tolerance in the paper's test2.
  double max_phase_per_step = 0.5;
  long max_steps = 100'000'000;
};

struct IntegrationStats {
  long accepted = 0, rejected = 0, left_domain = 0;
};

namespace detail {
inline void check_integration_options(const IntegrationOptions& options) {
  if (!(options.absolute_tolerance > 0) || !(options.relative_tolerance >= 0) || !(options.initial_step > 0) ||
      !(options.max_phase_per_step > 0))
    throw std::invalid_argument("integration: tolerances, initial step and phase per step must be positive");
}

// The largest step for the phase limit: options.max_phase_per_step of the fastest
// trigonometric argument, taken as `multiple` times the fastest angle (the first half of
// the state) at the initial rates r0.
template <class T, std::size_t N>
T max_step_of(const std::array<T, N>& r0, int multiple, const IntegrationOptions& options) {
  using std::abs;
  static_assert(N % 2 == 0, "a canonical state has as many momenta as angles");
  T fastest(0);
  for (std::size_t i = 0; i < N / 2; ++i) fastest = std::max(fastest, T(abs(r0[i])));
  fastest = multiple * fastest;
  return fastest > 0 ? T(options.max_phase_per_step) / fastest : std::numeric_limits<T>::infinity();
}

// GCC 12 misreports the copy of Odeint's default-constructed stepper into the controller as
// a use of uninitialised members (-Wuninitialized, reported inside Boost's headers).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Controlled RKF 7(8) on the integrated vector y (dy/dt = system(y, t)), landing on each
// output time, where state(y, t) is the state y stands for. A step after which that state
// leaves the domain (in_domain) is undone and retried with half the step.
//
// The time is t_out + τ, t_out the last output time. With compensated_time, τ restarts at
// each output and sums the steps with Kahan's compensation, so that the steps of an
// interval add up to it to an ulp of τ: y is advanced by h·(its rate) over each step h, and
// a rounded running time would make the steps of 30 periods sum to their span only to
// 10⁻¹⁰ s (3 × 10⁵ roundings of t ~ 4 × 10⁵ s in long double), integrating δ over the wrong
// span. Without it, τ = t from 0 (integrate_canonical's established behaviour).
template <class T, std::size_t N, class System, class StateOf, class InDomain>
std::vector<std::array<T, N>> rkf78_landing(const System& system, const StateOf& state, const InDomain& in_domain,
                                            std::array<T, N> y, T max_step, const std::vector<double>& times,
                                            const IntegrationOptions& options, IntegrationStats* stats,
                                            bool compensated_time) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<T, N>;
  using Stepper = odeint::runge_kutta_fehlberg78<State, T, State, T>;
  odeint::controlled_runge_kutta<Stepper> stepper(
      odeint::default_error_checker<T, odeint::array_algebra, odeint::default_operations>(
          T(options.absolute_tolerance), T(options.relative_tolerance)));
  IntegrationStats local;
  IntegrationStats& st = stats ? *stats : local;
  std::vector<State> out;
  out.reserve(times.size());
  T t_out(0), tau(0), dt = std::min(T(options.initial_step), max_step);
  for (double target_time : times) {
    if (!std::isfinite(target_time)) throw std::invalid_argument("integration times must be finite");
    const T target(target_time);
    if (target < t_out + tau) throw std::invalid_argument("integration times must be non-decreasing from 0");
    const T span = target - t_out;
    T compensation(0);  // Kahan: what the last addition to τ lost
    while (tau < span) {
      if (st.accepted + st.rejected > options.max_steps) throw std::runtime_error("integration: too many steps");
      const T attempted = std::min({dt, max_step, T(span - tau)});
      const bool last = attempted == span - tau;
      const State before = y;
      T t = t_out + tau;
      T step = attempted;  // try_step advances y and t on success and proposes the next step
      if (stepper.try_step(system, y, t, step) == odeint::success) {
        if (!in_domain(state(y, t))) {
          // The error estimate passed but the state left the domain: undo and halve.
          y = before;
          dt = attempted / 2;
          ++st.left_domain;
          continue;
        }
        ++st.accepted;
        if (last) {
          tau = span;  // land exactly on the output time
        } else if (compensated_time) {
          const T h = attempted - compensation, sum = tau + h;
          compensation = (sum - tau) - h;
          tau = sum;
        } else {
          tau = t - t_out;
        }
        dt = last ? std::max(dt, step) : step;
      } else {
        ++st.rejected;
        dt = step;
      }
    }
    if (compensated_time) {
      t_out = target;
      tau = 0;
    }
    out.push_back(state(y, t_out + tau));
  }
  return out;
}
#pragma GCC diagnostic pop
}  // namespace detail

// Rates: callable as rates(const std::array<T, N>& x) -> std::array<T, N> (dx/dt), on
// canonical states (the N/2 angles, then the momenta); in_domain(x) -> bool, the problem's
// domain; `multiple`: the fastest trigonometric argument of the equations turns at most
// that many times as fast as the fastest angle, for the phase limit. T is that of the
// initial state x. Returns the states at the given times (non-decreasing, from t = 0); time
// is carried in T too, so that the sum of the steps lands on each output time to T's
// precision. std::domain_error for an initial state outside the domain.
template <class Rates, class InDomain, class T, std::size_t N>
std::vector<std::array<T, N>> integrate_canonical(const Rates& rates, const InDomain& in_domain, std::array<T, N> x,
                                                  int multiple, const std::vector<double>& times,
                                                  const IntegrationOptions& options = {},
                                                  IntegrationStats* stats = nullptr) {
  using State = std::array<T, N>;
  if (!in_domain(x)) throw std::domain_error("initial state outside the problem's domain");
  detail::check_integration_options(options);
  // A Runge–Kutta stage may fall outside the domain too: its rates are NaN, which poisons
  // the step, and the domain check rejects it.
  auto system = [&](const State& s, State& dsdt, const T&) {
    if (in_domain(s))
      dsdt = rates(s);
    else
      dsdt.fill(std::numeric_limits<T>::quiet_NaN());
  };
  auto identity = [](const State& s, const T&) -> const State& { return s; };
  return detail::rkf78_landing(system, identity, in_domain, x, detail::max_step_of(rates(x), multiple, options), times,
                               options, stats, false);
}

// The same motion integrated as its departure from an unperturbed rotation:
//
//     x(t) = x₀ + ω t + δ(t),   dδ/dt = rates(x₀ + ω t + δ) − ω,   δ(0) = 0,
//
// ω = (ω_1, …, ω_P, 0, …, 0), the angles' unperturbed rates (for the paper's attitude
// problem the torque-free rates at x₀). Where the angles grow large while their departure
// from ω t stays small (over 30 periods of the paper's test1 the spin angle reaches
// 7 × 10⁴ rad while its departure stays below 0.3 rad), each step rounds δ, not the angle,
// so the round-off that limits integrate_canonical (an ulp of the angle per step,
// accumulated over the steps) falls to an ulp of δ. The phase ω t is formed from t at each
// evaluation, never accumulated, and t restarts from each output time; the trigonometric
// arguments carry its one rounding, which enters the rates multiplied by the perturbation's
// small ∂(rate)/∂(angle). The closer ω is to the mean motion, the smaller δ and its
// rounding. The stepper, the phase limit (taken from rates(x₀)) and the domain logic are
// those of integrate_canonical.
template <class Rates, class InDomain, class T, std::size_t N>
std::vector<std::array<T, N>> integrate_canonical_split(const Rates& rates, const InDomain& in_domain,
                                                        const std::array<T, N>& x0,
                                                        const std::array<T, N / 2>& angle_rates, int multiple,
                                                        const std::vector<double>& times,
                                                        const IntegrationOptions& options = {},
                                                        IntegrationStats* stats = nullptr) {
  using State = std::array<T, N>;
  if (!in_domain(x0)) throw std::domain_error("initial state outside the problem's domain");
  detail::check_integration_options(options);
  State omega{};
  for (std::size_t i = 0; i < N / 2; ++i) omega[i] = angle_rates[i];
  auto state = [&](const State& delta, const T& t) {
    State x;
    for (std::size_t i = 0; i < N; ++i) x[i] = x0[i] + (omega[i] * t + delta[i]);
    return x;
  };
  auto system = [&](const State& delta, State& ddelta_dt, const T& t) {
    const State x = state(delta, t);
    if (!in_domain(x)) {
      ddelta_dt.fill(std::numeric_limits<T>::quiet_NaN());
      return;
    }
    const State r = rates(x);
    for (std::size_t i = 0; i < N; ++i) ddelta_dt[i] = r[i] - omega[i];
  };
  return detail::rkf78_landing(system, state, in_domain, State{}, detail::max_step_of(rates(x0), multiple, options),
                               times, options, stats, true);
}

}  // namespace deprit
