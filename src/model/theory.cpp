#include "deprit/model/theory.hpp"

#include <stdexcept>

#include "deprit/model/problem.hpp"

namespace deprit::attitude {

Theory build_theory(int order, Gauge gauge, const TheoryProgress& progress, bool transformations) {
  // The generic theory of the model file (model/problem.hpp), repackaged: stage 1 averages
  // μ to order N, stage 2 ℓ′, whose generator reaches order N − 1 (K_{0,0} is inert and −nL′
  // drives, as in the paper for N = 4); the gauge is the model's of that name.
  deprit::Theory t = deprit::build_theory(problem(), order, progress, transformations, to_string(gauge));
  if (t.stages.size() != 2 || t.H.size() != 3 || t.frequencies.size() != 3)
    throw std::logic_error("models/attitude.toml: not the paper's two-stage theory of (3.1)");
  auto frequency = [&](const char* name) {
    for (auto& [n, f] : t.frequencies)
      if (n == name) return std::move(f);
    throw std::logic_error(std::string("models/attitude.toml: no frequency ") + name);
  };
  Series n_mu = frequency("n_mu"), n_nu = frequency("n_nu"), n_ell = frequency("n_ell");
  return Theory{order,
                gauge,
                t.symbols,
                {std::move(t.H[0]), std::move(t.H[1]), std::move(t.H[2])},
                std::move(t.stages[0]),
                std::move(t.stages[1]),
                std::move(n_mu),
                std::move(n_nu),
                std::move(n_ell),
                std::move(t.transformations),
                std::move(t.equations_of_motion)};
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
