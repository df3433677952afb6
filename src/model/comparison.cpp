#include "deprit/model/comparison.hpp"

#include <boost/multiprecision/float128.hpp>
#include <cmath>
#include <future>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "deprit/io/json.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/attitude_integration.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/theory.hpp"
#include "deprit/numerics/rate_evaluator.hpp"

namespace deprit {

namespace {
using Quad = boost::multiprecision::float128;

// The check integration of the error bound: 100 times looser, and 0.7 of the phase per
// step so that its steps differ from the reference's even where both are phase-limited.
constexpr double kCheckToleranceFactor = 100, kCheckPhaseFactor = 0.7;

// Hamilton's equations of (2.9) (the engine's rate_ell … rate_N), interpreted in T.
template <class T>
class InterpretedRates {
 public:
  InterpretedRates(const std::vector<std::pair<std::string, Series>>& equations, const AttitudeParameters<double>& p)
      : p_{T(p.a1), T(p.a3), T(p.n), T(p.kappa)}, evaluator_(pointers(equations)) {}
  AndoyerVectorOf<T> operator()(const AndoyerVectorOf<T>& x) const {
    const auto sym = andoyer_symbols(AndoyerState<T>::from_array(x), p_);
    const std::array<T, 3> angles{x[0], x[1], x[2]};
    const auto v = evaluator_(std::span<const T>(sym), std::span<const T>(angles));
    return {v[0], v[1], v[2], v[3], v[4], v[5]};
  }

 private:
  static std::vector<const Series*> pointers(const std::vector<std::pair<std::string, Series>>& equations) {
    std::vector<const Series*> v;
    for (const auto& [name, s] : equations) v.push_back(&s);
    return v;
  }
  AttitudeParameters<T> p_;
  SeriesEvaluator<T> evaluator_;
};

// The rates of the extended reference: the state, and the symbols (3.3) formed from it, in
// long double; the series' terms in double, with n, κ, a₁, a₃ folded into the
// coefficients (RateEvaluator). At J = 10⁻³ (test1) sin J = √(1 − N²/M²) loses six digits
// to cancellation, which in double costs 10⁻¹² rad in μ per period against the quad
// integration; with the symbols in long double the double terms cost 10⁻¹⁵, a random
// rounding of each rate that the steps average (docs/numerics.md). The angles are reduced
// to [−π, π] in long double first, so that their double values carry 10⁻¹⁶ rad, not an
// ulp of μ ~ 10⁴ rad.
class ExtendedRates {
 public:
  using Ld = long double;
  ExtendedRates(const std::vector<std::pair<std::string, Series>>& equations, const AttitudeParameters<double>& p)
      : p_{Ld(p.a1), Ld(p.a3), Ld(p.n), Ld(p.kappa)},
        evaluator_(series_of(equations), {{3, p.n}, {4, p.kappa}, {5, p.a1}, {6, p.a3}}) {}
  AndoyerVectorOf<Ld> operator()(const AndoyerVectorOf<Ld>& x) const {
    constexpr Ld two_pi = 2 * std::numbers::pi_v<Ld>;
    const auto s = andoyer_symbols(AndoyerState<Ld>::from_array(x), p_);
    std::array<double, 11> symbols;
    for (std::size_t i = 0; i < 11; ++i) symbols[i] = static_cast<double>(s[i]);
    const std::array<double, 3> angles{static_cast<double>(std::remainder(x[0], two_pi)),
                                       static_cast<double>(std::remainder(x[1], two_pi)),
                                       static_cast<double>(std::remainder(x[2], two_pi))};
    const auto r = evaluator_(symbols, angles);
    return {r[0], r[1], r[2], r[3], r[4], r[5]};
  }

 private:
  static std::array<const Series*, 6> series_of(const std::vector<std::pair<std::string, Series>>& equations) {
    if (equations.size() != 6) throw std::invalid_argument("the equations of motion are six series");
    return {&equations[0].second, &equations[1].second, &equations[2].second,
            &equations[3].second, &equations[4].second, &equations[5].second};
  }
  AttitudeParameters<Ld> p_;
  RateEvaluator<double, kAttitudeSymbols, 3> evaluator_;
};

struct Model {
  attitude::PaperCase c;
  std::vector<std::pair<std::string, Series>> equations;
  Series K;
};

// An integration in T with its conservation of K (evaluated in quad, so that the measure
// is not limited by the evaluation) and of N. The states are returned in quad (exactly
// those of T), so that differences between two quad integrations are not lost to the
// rounding of μ ~ 10⁴ rad to double.
template <class T>
std::vector<AndoyerVectorOf<Quad>> integrate(const Model& m, const std::vector<double>& times, double tolerance,
                                             double max_phase, IntegrationRun& run) {
  AndoyerVectorOf<T> x0;
  const AndoyerVector d0 = m.c.osculating.as_array();
  for (std::size_t i = 0; i < 6; ++i) x0[i] = T(d0[i]);
  IntegrationOptions io;
  io.absolute_tolerance = tolerance;
  io.max_phase_per_step = max_phase;
  IntegrationStats stats;
  std::vector<AndoyerVectorOf<T>> states;
  if constexpr (std::is_same_v<T, long double>) {
    // The unperturbed rotation: the torque-free rates (κ = 0) at the initial state.
    AttitudeParameters<double> torque_free = m.c.parameters;
    torque_free.kappa = 0;
    const auto omega = ExtendedRates(m.equations, torque_free)(x0);
    states = integrate_andoyer_split(ExtendedRates(m.equations, m.c.parameters), x0, {omega[0], omega[1], omega[2]},
                                     times, io, &stats);
  } else {
    states = integrate_andoyer(InterpretedRates<T>(m.equations, m.c.parameters), x0, times, io, &stats);
  }
  run.tolerance = tolerance;
  run.max_phase_per_step = max_phase;
  run.steps = stats.accepted;
  const AttitudeParameters<Quad> p{Quad(m.c.parameters.a1), Quad(m.c.parameters.a3), Quad(m.c.parameters.n),
                                   Quad(m.c.parameters.kappa)};
  auto energy = [&](const AndoyerVectorOf<T>& x) {
    const AndoyerState<Quad> s{Quad(x[0]), Quad(x[1]), Quad(x[2]), Quad(x[3]), Quad(x[4]), Quad(x[5])};
    const auto sym = andoyer_symbols(s, p);
    const std::array<Quad, 3> angles{s.ell, s.mu, s.nu};
    return evaluate<Quad>(m.K, std::span<const Quad>(sym), std::span<const Quad>(angles));
  };
  const Quad K0 = energy(x0);
  Quad energy_drift(0), N_drift(0);
  std::vector<AndoyerVectorOf<Quad>> out;
  out.reserve(states.size());
  for (const auto& x : states) {
    energy_drift = std::max(energy_drift, Quad(abs(energy(x) - K0) / abs(K0)));
    N_drift = std::max(N_drift, Quad(abs(Quad(x[5]) - Quad(x0[5])) / Quad(x0[5])));
    AndoyerVectorOf<Quad> v;
    for (std::size_t i = 0; i < 6; ++i) v[i] = Quad(x[i]);
    out.push_back(v);
  }
  run.energy_drift = static_cast<double>(energy_drift);
  run.N_drift = static_cast<double>(N_drift);
  return out;
}

// Largest differences a − b over the samples, as ErrorSummary::max_abs: μ, ν, ℓ (that of
// λ = ℓ + nt) absolute, M and L relative.
std::array<double, 5> max_difference(const std::vector<AndoyerVectorOf<Quad>>& a,
                                     const std::vector<AndoyerVectorOf<Quad>>& b) {
  std::array<Quad, 5> m{};
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Quad d[5] = {a[k][1] - b[k][1], a[k][2] - b[k][2], a[k][0] - b[k][0], (a[k][4] - b[k][4]) / b[k][4],
                       (a[k][3] - b[k][3]) / b[k][3]};
    for (std::size_t i = 0; i < 5; ++i) m[i] = std::max(m[i], Quad(abs(d[i])));
  }
  return {static_cast<double>(m[0]), static_cast<double>(m[1]), static_cast<double>(m[2]), static_cast<double>(m[3]),
          static_cast<double>(m[4])};
}

std::vector<AndoyerVectorOf<Quad>> run_of(Reference type, const Model& m, const std::vector<double>& times, double tolerance,
                                  double max_phase, IntegrationRun& run) {
  run.type = type;
  switch (type) {
    case Reference::quad: return integrate<Quad>(m, times, tolerance, max_phase, run);
    case Reference::extended: return integrate<long double>(m, times, tolerance, max_phase, run);
    default: return integrate<double>(m, times, tolerance, max_phase, run);
  }
}

std::vector<double> sample_times(const ComparisonOptions& o, double period) {
  std::vector<double> times;
  for (int k = 0; k <= o.samples; ++k) times.push_back(k * o.periods * period / o.samples);
  return times;
}

void check_options(const ComparisonOptions& o) {
  if (!(o.periods > 0) || !std::isfinite(o.periods)) throw std::invalid_argument("the number of periods must be positive");
  if (o.samples < 1) throw std::invalid_argument("the number of samples must be at least 1");
  for (double tol : {o.tolerance, o.quad_tolerance, o.extended_tolerance})
    if (!(tol > 0) || !std::isfinite(tol)) throw std::invalid_argument("integration tolerances must be positive");
  for (double phase : {o.max_phase_per_step, o.quad_max_phase_per_step, o.extended_max_phase_per_step})
    if (!(phase > 0) || !std::isfinite(phase)) throw std::invalid_argument("the phase per integration step must be positive");
}

ErrorSummary summarise(const std::vector<ErrorSample>& e, double period) {
  ErrorSummary s;
  double st = 0, stt = 0;
  std::array<double, 3> sy{}, sty{};
  for (const auto& x : e) {
    const double v[5] = {x.mu, x.nu, x.lambda, x.M, x.L};
    for (std::size_t i = 0; i < 5; ++i) s.max_abs[i] = std::max(s.max_abs[i], std::fabs(v[i]));
    st += x.t;
    stt += x.t * x.t;
    for (std::size_t i = 0; i < 3; ++i) {
      sy[i] += v[i];
      sty[i] += x.t * v[i];
    }
  }
  const double n = static_cast<double>(e.size()), den = n * stt - st * st;
  for (std::size_t i = 0; i < 3; ++i)
    s.drift_per_period[i] = den > 0 ? (n * sty[i] - st * sy[i]) / den * period : 0.0;
  return s;
}
}  // namespace

std::string to_string(Reference reference) {
  switch (reference) {
    case Reference::automatic: return "auto";
    case Reference::double_precision: return "double";
    case Reference::extended: return "extended";
    case Reference::quad: return "quad";
  }
  throw std::invalid_argument("unknown reference");
}

Reference parse_reference(const std::string& name) {
  for (Reference r : {Reference::automatic, Reference::double_precision, Reference::extended, Reference::quad})
    if (to_string(r) == name) return r;
  throw std::invalid_argument("the reference must be auto, double, extended or quad, got '" + name + "'");
}

Reference resolved_reference(const ComparisonOptions& o) {
  return o.reference == Reference::automatic ? Reference::extended : o.reference;
}

namespace {
Model model_of(const ComparisonOptions& o) {
  const SymbolSetPtr symbols = attitude::symbol_set();
  return {attitude::paper_case(o.case_name, o.gm, o.spin), attitude::equations_of_motion(symbols),
          attitude::hamiltonian(symbols)};
}

// The settings of a type: tolerance and phase per step.
std::pair<double, double> settings(const ComparisonOptions& o, Reference type) {
  switch (type) {
    case Reference::quad: return {o.quad_tolerance, o.quad_max_phase_per_step};
    case Reference::extended: return {o.extended_tolerance, o.extended_max_phase_per_step};
    default: return {o.tolerance, o.max_phase_per_step};
  }
}

std::vector<std::array<double, 6>> rounded(const std::vector<AndoyerVectorOf<Quad>>& states) {
  std::vector<std::array<double, 6>> out;
  for (const auto& x : states)
    out.push_back({static_cast<double>(x[0]), static_cast<double>(x[1]), static_cast<double>(x[2]),
                   static_cast<double>(x[3]), static_cast<double>(x[4]), static_cast<double>(x[5])});
  return out;
}
}  // namespace

std::vector<std::array<double, 6>> integrate_case(const ComparisonOptions& o, Reference type, IntegrationRun* run) {
  check_options(o);
  if (type == Reference::automatic) type = resolved_reference(o);
  const Model m = model_of(o);
  const auto [tolerance, max_phase] = settings(o, type);
  IntegrationRun local;
  return rounded(run_of(type, m, sample_times(o, m.c.orbital_period), tolerance, max_phase, run ? *run : local));
}

ReferenceIntegration integrate_reference(const ComparisonOptions& o) {
  check_options(o);
  const Model m = model_of(o);
  const Reference type = resolved_reference(o);
  const double tolerance = settings(o, type).first, max_phase = settings(o, type).second;
  ReferenceIntegration r;
  r.times = sample_times(o, m.c.orbital_period);
  // The check on a second thread (the two share only the model, read-only); should the
  // reference throw, the future's destructor waits for the check before the model goes.
  auto check_run = std::async(std::launch::async, [&] {
    return run_of(type, m, r.times, kCheckToleranceFactor * tolerance, kCheckPhaseFactor * max_phase, r.check);
  });
  const auto states = run_of(type, m, r.times, tolerance, max_phase, r.run);
  const auto check = check_run.get();
  r.error_bound = max_difference(states, check);
  if (type == Reference::quad) {
    r.has_double = true;
    const auto d = run_of(Reference::double_precision, m, r.times, o.tolerance, o.max_phase_per_step, r.double_run);
    r.double_deviation = max_difference(d, states);
  }
  r.states = rounded(states);
  return r;
}

ComparisonResult compare_with_reference(const ComparisonOptions& o, const ReferenceIntegration& reference) {
  check_options(o);
  const attitude::PaperCase c = attitude::paper_case(o.case_name, o.gm, o.spin);
  if (reference.times != sample_times(o, c.orbital_period) || reference.states.size() != reference.times.size())
    throw std::invalid_argument("the reference integration is not of this case, GM, span and sampling");
  const attitude::Theory theory = attitude::build_theory(o.order, o.gauge, {}, true);
  const SeriesDocument doc{theory.symbols, attitude::named_series(theory)};
  AttitudePropagator<double, attitude::InterpretedTheory<double>> analytical(attitude::InterpretedTheory<double>(doc), c.parameters,
                                                                   c.osculating);
  ComparisonResult r{o, c.orbital_period, analytical.mean().as_array(),
                     {analytical.frequencies()[0], analytical.frequencies()[1], analytical.frequencies()[2]},
                     {}, {}, {}, {}, {}, {}, {}, reference.run.steps, reference};
  const auto& mean = r.mean_elements;
  const auto& q = c.parameters;
  for (std::size_t k = 0; k < reference.times.size(); ++k) {
    const double t = reference.times[k];
    const auto& x = reference.states[k];
    r.numerical.push_back({t, x[0], x[1], x[2], x[3], x[4], x[5]});
    for (auto terms : {TheoryTerms::secular, TheoryTerms::full}) {
      const auto a = analytical.state(t, terms).as_array();
      // λ = ℓ + nt on both sides: its difference is that of ℓ.
      const ErrorSample e{t, a[1] - x[1], a[2] - x[2], a[0] - x[0], (a[4] - x[4]) / x[4], (a[3] - x[3]) / x[3]};
      (terms == TheoryTerms::secular ? r.secular : r.full).push_back(e);
    }
    r.torque_free.push_back({t, x[1] - (mean[1] + q.a1 * mean[4] * t), x[2] - (mean[2] - (q.a1 - q.a3) * mean[5] * t),
                             x[0] + q.n * t - mean[0], (x[4] - mean[4]) / mean[4], (x[3] - mean[3]) / mean[3]});
  }
  r.secular_summary = summarise(r.secular, c.orbital_period);
  r.full_summary = summarise(r.full, c.orbital_period);
  r.torque_free_summary = summarise(r.torque_free, c.orbital_period);
  return r;
}

ComparisonResult compare_with_integration(const ComparisonOptions& o) {
  check_options(o);
  if (o.order < 1 || o.order > attitude::kMaxOrder)
    throw std::invalid_argument("the order must be in 1.." + std::to_string(attitude::kMaxOrder));
  return compare_with_reference(o, integrate_reference(o));
}

}  // namespace deprit
