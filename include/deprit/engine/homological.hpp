// Homological equations solved by quadrature.
//
// At each order m Deprit's method leaves the equation  L₀ W_m = K_m − H̃_m  (the paper's
// "homological equation", Section 3), where H̃_m is known. When L₀ = ω ∂/∂θ with ω a
// monomial free of the angles — ω = 1 for the Duffing oscillator's θ, the paper's (3.4) and
// (3.6) for its two stages — it is
// solved by quadrature: the new term is the average  K_m = ⟨H̃_m⟩_θ  and
//     W_m = (1/ω) ∫ (K_m − H̃_m) dθ  +  φ_m,
// where φ_m, free of θ, is in the kernel of L₀: the generator gauge.
#pragma once

#include <cstddef>
#include <functional>

#include "deprit/kernel/series.hpp"

namespace deprit {

// The choice of φ_m, as a function of the index m of the generator term and of its
// zero-mean part W_m (the quadrature above). It changes the later terms of the normal form
// of the stage and its transformation equations; in the attitude theory it leaves the
// double-averaged Hamiltonian (3.7) and the frequencies (3.9) unchanged (docs/engine.md).
// The empty rule is φ_m = 0: generators of zero average over the eliminated angle.
using GaugeRule = std::function<Series(int m, const Series& zero_mean_W)>;

// ½[f(θ = 0) + f(θ = π)]: the value at θ = 0 of the harmonics of f even in θ, free of θ.
// (The φ_3 that the paper's K_{0,4} implies, docs/errata.md.)
Series even_harmonics_at_zero(const Series& f, std::size_t angle);

struct HomologicalSolution {
  Series K;  // the new Hamiltonian term
  Series W;  // the generator term
};

class HomologicalSolver {
 public:
  // L₀ = omega ∂/∂θ_angle; omega must be a single monomial without trigonometric part.
  HomologicalSolver(std::size_t angle, Series omega, GaugeRule gauge = {});

  // Solves L₀ W_m = K_m − known for K_m and W_m, m being the index of the generator term
  // (the gauge rule's argument). std::logic_error if the rule's φ_m depends on θ.
  HomologicalSolution solve(const Series& known, int m) const;
  // L₀ applied to a series: omega ∂f/∂θ.
  Series apply(const Series& f) const;

  std::size_t angle() const noexcept { return angle_; }
  const Series& omega() const noexcept { return omega_; }
  const GaugeRule& gauge() const noexcept { return gauge_; }

 private:
  std::size_t angle_;
  Series omega_;
  std::vector<int> omega_exponents_;
  GaugeRule gauge_;
};

}  // namespace deprit
