// One averaging stage: a Lie transform that removes one angle from a Hamiltonian
// H = Σ εᵐ/m! H_m, with the homological equation solved by quadrature.
//
// The driving term is the first H_r whose frequency ω = −∂H_r/∂p_θ along the eliminated
// angle θ is not zero. The terms before it must be inert — Poisson-commuting with every
// H_m (checked exactly) — as K_{0,0} = ½a₁M′² − ½(a₁−a₃)N² is in the paper's second
// stage, where μ is already gone: it cannot drive the elimination of ℓ′, and the Coriolis
// term −nL′ of first order does ((3.6)). Inert terms pass through the transformation
// unchanged, so the stage re-indexes: with H = Σ_{m<r} εᵐ/m! H_m + εʳ Σ_j εʲ/j! G_j,
// G_j = j!/(j+r)! H_{j+r}, Deprit's triangle runs on G to order N − r, and the new terms
// are K_{j+r} = (j+r)!/j! K′_j; the generator is the same, so W_k is fixed at order k + r.
// See docs/engine.md.
#pragma once

#include <string>
#include <vector>

#include "deprit/engine/triangle.hpp"

namespace deprit {

struct AveragingStage {
  std::vector<Series> K;  // K_0 … K_N of the averaged Hamiltonian
  std::vector<Series> W;  // W_1 … W_{N−r}, stored from index 0
  int inert_terms = 0;    // r
  Series omega;           // the frequency of L₀ = ω ∂/∂θ
};

// gauge: φ_k of the stage's generator term W_k (empty: zero mean over the angle).
AveragingStage average_angle(const std::vector<Series>& H, std::size_t angle, const PhaseSpace& space, int order,
                             const GaugeRule& gauge = {}, const Progress& progress = {});

}  // namespace deprit
