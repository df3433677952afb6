// The Section 4 experiment: the analytical theory against a numerical integration of the
// non-averaged equations, sampled over a number of orbital periods.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "deprit/model/cases.hpp"
#include "deprit/model/gauge.hpp"

namespace deprit {

// The reference integration. Over 30 periods of test1 (μ reaches 5 × 10⁴ rad) the
// round-off of a double integration accumulates to 10⁻⁷ rad in μ, as large as the error of
// the fourth-order theory. The extended reference integrates each variable's departure
// from the unperturbed rotation (integrate_andoyer_split) in long double, which keeps its
// error below 10⁻¹³ rad at a few seconds; quad (boost::multiprecision::float128, a
// 113-bit significand, without the split) is the slow independent check (docs/numerics.md).
enum class Reference {
  automatic,         // "auto": extended, whatever the span
  double_precision,  // "double"
  extended,          // "extended"
  quad,              // "quad"
};

// "auto", "double", "extended", "quad"; parse_reference throws std::invalid_argument for
// another name.
std::string to_string(Reference reference);
Reference parse_reference(const std::string& name);

struct ComparisonOptions {
  std::string case_name = "test1";
  int order = 4;
  Gauge gauge = Gauge::zero_mean;
  double periods = 30;
  int samples = 3000;             // t_k = k·P·T/K, k = 0…K
  double gm = attitude::kPaperGM;  // km³/s²
  attitude::SpinRate spin = attitude::SpinRate::axial;
  double tolerance = 1e-13;       // absolute tolerance of the double integration
  double max_phase_per_step = 0.5;
  Reference reference = Reference::automatic;
  double quad_tolerance = 1e-20;  // absolute tolerance of the quad integration
  // RKF 7(8)'s embedded error estimate (k₁ + k₁₁ − k₁₂ − k₁₃) vanishes on a quadrature, and
  // the motion here is nearly one (linear angles, a small periodic perturbation): in test2
  // it passes 0.5 rad steps whose error is 10⁻¹⁵, so the phase limit, not the tolerance, sets
  // the quad integration's accuracy (10⁻¹⁹ at 0.25 rad over 0.2 periods of test2).
  double quad_max_phase_per_step = 0.25;
  // The extended reference: phase-limited (no step rejected) at these settings in test1
  // and test2. At 0.5 rad per step its truncation over 30 periods of test2 is 2.9 × 10⁻¹²
  // rad in μ (against 0.175 rad); at 0.25 rad, 1.1 × 10⁻¹⁴, the size of its rounding.
  double extended_tolerance = 1e-15;
  double extended_max_phase_per_step = 0.25;
};

// Automatic resolved: extended.
Reference resolved_reference(const ComparisonOptions& options);

// Differences analytical − numerical at one sample: μ, ν, λ absolute (rad), M and L
// relative.
struct ErrorSample {
  double t, mu, nu, lambda, M, L;
};

struct ErrorSummary {
  std::array<double, 5> max_abs{};        // μ, ν, λ, M, L
  std::array<double, 3> drift_per_period{};  // least-squares slope × orbital period: μ, ν, λ
};

// One integration of the non-averaged equations over the samples.
struct IntegrationRun {
  Reference type = Reference::double_precision;  // double_precision, extended or quad
  double tolerance = 0, max_phase_per_step = 0;
  long steps = 0;
  // Conservation over the samples: max |K(t) − K(0)| / |K(0)| with K the Hamiltonian (2.9),
  // and max |N(t) − N(0)| / N(0). N is an exact integral (ν is cyclic in (2.9), rate_N = 0),
  // so its drift is 0 unless the integrator itself moves it.
  double energy_drift = 0, N_drift = 0;
};

// The reference the theory is judged against, with its own error bound: the same
// integration repeated with a tolerance 100 times looser and 0.7 of the phase per step
// (so that a phase-limited integration does not repeat the same steps and the same
// round-off), the bound being the largest difference between the two over the samples.
// The two run concurrently.
struct ReferenceIntegration {
  IntegrationRun run, check;
  std::array<double, 5> error_bound{};  // μ, ν, λ absolute (rad), M and L relative
  // With the quad reference, the double integration as well (its conservation, and its
  // largest difference from the reference): what a double reference would have cost.
  bool has_double = false;
  IntegrationRun double_run;
  std::array<double, 5> double_deviation{};  // μ, ν, λ absolute (rad), M and L relative
  std::vector<double> times;
  std::vector<std::array<double, 6>> states;  // ℓ, μ, ν, L, M, N of run, rounded to double
};

struct ComparisonResult {
  ComparisonOptions options;
  double orbital_period;
  std::array<double, 6> mean_elements;  // ℓ″, μ″, ν″, L″, M′, N at t = 0
  std::array<double, 3> frequencies;    // n_μ, n_ν, n_ℓ
  std::vector<std::array<double, 7>> numerical;  // t, ℓ, μ, ν, L, M, N
  std::vector<ErrorSample> secular, full;
  ErrorSummary secular_summary, full_summary;
  // Figure 3: numerical − torque-free rotation from the double-averaged initial state,
  // μ̃ = μ₀″ + a₁M′t, ν̃ = ν₀″ − (a₁ − a₃)Nt, λ̃ = λ₀″ (and M, L relative to M′, L″): near the
  // special configurations of (3.10) the theory's secular terms are almost those of the
  // torque-free rotation, and the drifts show how far from it the motion really is.
  std::vector<ErrorSample> torque_free;
  ErrorSummary torque_free_summary;
  long integration_steps;
  ReferenceIntegration reference;
};

// The reference integration alone (it does not depend on the order or the gauge, so an
// order sweep integrates once). Throws std::invalid_argument for a bad case, period count,
// sample count or tolerance.
ReferenceIntegration integrate_reference(const ComparisonOptions& options);

// One integration of the case over the samples, in the given type (double_precision,
// extended or quad) at that type's settings of options: one of integrate_reference's two,
// alone (for the benchmarks). The states ℓ, μ, ν, L, M, N at the sample times, rounded to
// double.
std::vector<std::array<double, 6>> integrate_case(const ComparisonOptions& options, Reference type,
                                                  IntegrationRun* run = nullptr);

// The theory of options.order against a reference from integrate_reference with the same
// case, GM, periods and samples (std::invalid_argument otherwise).
ComparisonResult compare_with_reference(const ComparisonOptions& options, const ReferenceIntegration& reference);

// Both: integrate_reference, then compare_with_reference. Throws std::invalid_argument for
// a bad case, order, period count, sample count or tolerance.
ComparisonResult compare_with_integration(const ComparisonOptions& options);

}  // namespace deprit
