#include "deprit/model/theory.hpp"

#include <stdexcept>

#include "deprit/engine/transformation.hpp"
#include "deprit/kernel/parallel.hpp"

namespace deprit::attitude {

namespace {
// Δ = Σ_n ξ^{(n)}/n! for the six Andoyer variables, both directions, one transformation.
// The twelve triangles share only the (immutable) generator, so they run on all cores; the
// results are stored in a fixed order, so the output does not depend on the scheduling.
void add_transformations(int stage, const std::vector<Series>& W, int order, const PhaseSpace& space,
                         std::vector<std::pair<std::string, Series>>& out) {
  const SymbolSetPtr& symbols = space.symbols();
  constexpr std::size_t kJobs = 2 * kVariables.size();  // direct, then inverse
  std::vector<Series> deltas(kJobs, Series(symbols));
  const std::vector<Gradient> generator = generator_gradients(W, space);
  parallel_for(kJobs, hardware_threads(), [&](std::size_t job) {
    const bool direct = job < kVariables.size();
    const std::size_t v = job % kVariables.size();
    const CanonicalCoordinate xi{v < 3 ? CanonicalCoordinate::angle : CanonicalCoordinate::momentum, v % 3};
    deltas[job] = transformation_delta(xi, generator, space, order, direct);
  });
  for (std::size_t job = 0; job < kJobs; ++job) {
    std::string name = "T";  // appended piecewise: GCC 12 misreports -Wrestrict on a + chain
    name += std::to_string(stage);
    name += job < kVariables.size() ? "_direct_" : "_inverse_";
    name += kVariables[job % kVariables.size()];
    out.emplace_back(std::move(name), std::move(deltas[job]));
  }
}
}  // namespace

Theory build_theory(int order, Gauge gauge, const TheoryProgress& progress, bool transformations) {
  if (order < 1 || order > kMaxOrder)
    throw std::invalid_argument("the order of the theory must be between 1 and " + std::to_string(kMaxOrder) +
                                ", got " + std::to_string(order));
  const SymbolSetPtr symbols = symbol_set();
  const PhaseSpace space = phase_space(symbols);
  const std::array<Series, 3> H = ordered_hamiltonian(symbols);
  const std::size_t ell = symbols->angle_index("ell"), mu = symbols->angle_index("mu");

  auto report = [&](int stage) -> Progress {
    if (!progress) return {};
    return [&progress, stage](int m, std::size_t terms, double s) { progress(stage, m, terms, s); };
  };
  // First transformation: average μ to order N.
  AveragingStage first =
      average_angle({H.begin(), H.end()}, mu, space, order, first_transformation_gauge(gauge, mu), report(1));
  // Second transformation: average ℓ′; K_{0,0} is inert and −nL′ drives, so the
  // generator reaches order N − 1 (as in the paper for N = 4); zero mean under every
  // gauge (model/gauge.hpp).
  AveragingStage second = average_angle(first.K, ell, space, order, {}, report(2));

  Series K(symbols);
  Rational factorial(1);
  for (std::size_t m = 0; m < second.K.size(); ++m) {
    if (m > 0) factorial *= Rational(static_cast<std::int64_t>(m));
    K += second.K[m] / factorial;
  }
  Series n_mu = partial_momentum(K, symbols->symbol_index("M"), space);
  Series n_nu = partial_momentum(K, symbols->symbol_index("N"), space);
  Series n_ell = partial_momentum(K, symbols->symbol_index("L"), space);
  std::vector<std::pair<std::string, Series>> equations;
  if (transformations) {
    add_transformations(1, first.W, order, space, equations);
    add_transformations(2, second.W, order - 1, space, equations);
  }
  return Theory{order, gauge, symbols, H, std::move(first), std::move(second),
                std::move(n_mu), std::move(n_nu), std::move(n_ell), std::move(equations),
                equations_of_motion(symbols)};
}

std::vector<std::pair<std::string, Series>> named_series(const Theory& t) {
  std::vector<std::pair<std::string, Series>> out;
  auto add_all = [&](const std::string& prefix, const std::vector<Series>& v, std::size_t first_index) {
    for (std::size_t m = 0; m < v.size(); ++m) out.emplace_back(prefix + std::to_string(m + first_index), v[m]);
  };
  add_all("H_", {t.H.begin(), t.H.end()}, 0);
  add_all("K1_", t.first.K, 0);
  add_all("W1_", t.first.W, 1);
  add_all("K2_", t.second.K, 0);
  add_all("W2_", t.second.W, 1);
  out.emplace_back("n_mu", t.n_mu);
  out.emplace_back("n_nu", t.n_nu);
  out.emplace_back("n_ell", t.n_ell);
  out.insert(out.end(), t.equations_of_motion.begin(), t.equations_of_motion.end());
  out.insert(out.end(), t.transformations.begin(), t.transformations.end());
  return out;
}

}  // namespace deprit::attitude
