// The paper's double-averaged theory (Section 3): the first Lie transform averages the
// spin angle μ, the second the orbital angle ℓ′; the secular frequencies follow from the
// double-averaged Hamiltonian (3.7)–(3.9).
#pragma once

#include <functional>
#include <string>

#include "deprit/engine/averaging.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/gauge.hpp"

namespace deprit::attitude {

struct Theory {
  int order;
  Gauge gauge;
  SymbolSetPtr symbols;
  std::array<Series, 3> H;  // (3.1)
  AveragingStage first;     // μ: K1_m = K_{0,m} of (3.5), W1_m
  AveragingStage second;    // ℓ′: K2_m = K_m of (3.7), W2_m
  Series n_mu, n_nu, n_ell; // ∂K/∂M′, ∂K/∂N, ∂K/∂L″ of K = Σ_{m≤N} K_m/m!
  // Transformation equations, empty when not requested: (name, Δ) with names
  // T{1,2}_{direct,inverse}_{ell,mu,nu,L,M,N}. Each Δ = Σ_n ξ^{(n)}/n! is the difference
  // new − old (direct: old coordinate minus new, as a function of the new ones; inverse:
  // new minus old, as a function of the old ones). The first transformation is carried to
  // order N, the second to order N − 1 (as the paper does for N = 4).
  std::vector<std::pair<std::string, Series>> transformations;
  // Hamilton's equations of the non-averaged problem (rate_ell … rate_N), see
  // attitude::equations_of_motion.
  std::vector<std::pair<std::string, Series>> equations_of_motion;
};

// The Andoyer variables in the order of the transformation-equation names.
inline constexpr std::array<const char*, 6> kVariables = {"ell", "mu", "nu", "L", "M", "N"};

// Per order of each stage: (stage 1 or 2, order, terms, seconds).
using TheoryProgress = std::function<void(int stage, int order, std::size_t terms, double seconds)>;

// The highest order deprit accepts (exponents and multipliers must stay in the packed
// range; the cost grows steeply with the order, see docs/performance.md): the generic one.
inline constexpr int kMaxOrder = kMaxProblemOrder;

// The generic build_theory (model/problem.hpp) of attitude::problem(), the model file,
// under the gauge of that name, in the paper's terms. Throws std::invalid_argument for an
// order outside [1, kMaxOrder].
Theory build_theory(int order, Gauge gauge = Gauge::zero_mean, const TheoryProgress& progress = {},
                    bool transformations = false);

// The theory's series under their interchange names: H_m, K1_m, W1_m, K2_m, W2_m, n_mu,
// n_nu, n_ell (W1_m for m = 1…N, W2_m for m = 1…N−1), rate_<var>, then T*_<var>.
std::vector<std::pair<std::string, Series>> named_series(const Theory& theory);

}  // namespace deprit::attitude
