#include "deprit/engine/triangle.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "deprit/kernel/calculus.hpp"
#include "deprit/kernel/parallel.hpp"
#include "triangle_table.hpp"

namespace deprit {

using detail::check_order;
using detail::Triangle;

NormalForm deprit_normal_form(const std::vector<Series>& H, const PhaseSpace& space, const HomologicalSolver& solver,
                              int order, const Progress& progress) {
  check_order(order);
  if (H.empty()) throw std::invalid_argument("deprit_normal_form needs at least H_0");
  auto H_at = [&](int m) {
    return static_cast<std::size_t>(m) < H.size() ? H[static_cast<std::size_t>(m)] : Series(space.symbols());
  };
  // {H_0, W} = L₀W is checked at every order. When H_0 is free of the angles,
  // {H_0, W} = −Σ_k ∂H_0/∂p_k ∂W/∂q_k, so it suffices that −∂H_0/∂p_θ = ω (checked once) and
  // that W is free of every other angle whose momentum H_0 depends on; otherwise (or if
  // that fails) the full bracket is compared.
  const Series H0 = H_at(0);
  bool angle_free = true;
  for (const auto& pair : space.pairs()) angle_free = angle_free && partial_angle(H0, pair.angle).is_zero();
  std::vector<std::size_t> coupled;  // angles of the other pairs with ∂H_0/∂p ≠ 0
  bool drives = false;
  for (const auto& pair : space.pairs()) {
    const Series dp = partial_momentum(H0, pair.momentum, space);
    if (pair.angle == solver.angle())
      drives = dp == -solver.omega();
    else if (!dp.is_zero())
      coupled.push_back(pair.angle);
  }
  const bool quick_check = angle_free && drives;
  auto consistent = [&](const Series& W, const Series& L0W) {
    if (quick_check && std::all_of(coupled.begin(), coupled.end(),
                                   [&](std::size_t q) { return !depends_on_angle(W, q); }))
      return true;
    return poisson_bracket(H0, W, space) == L0W;
  };
  NormalForm nf;
  Triangle T(space, nf.W, order, {}, hardware_threads());
  T.extend(H_at(0));
  nf.K.push_back(H_at(0));
  for (int n = 1; n <= order; ++n) {
    const auto start = std::chrono::steady_clock::now();
    T.extend(H_at(n));  // with W_n = 0 for now: the last entry is H̃_n
    HomologicalSolution sol = solver.solve(T.last(), n);
    const Series L0W = solver.apply(sol.W);
    if (!consistent(sol.W, L0W))
      throw std::logic_error("the homological operator does not match {H_0, .}: the averaging plan is inconsistent with H_0");
    T.correct(L0W, 1);  // {H_0, W_n} enters the diagonal at row 1
    if (!(T.last() == sol.K))
      throw std::logic_error("Deprit triangle: K_m differs from the solution of the homological equation");
    nf.K.push_back(std::move(sol.K));
    nf.W.push_back(std::move(sol.W));
    if (progress) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress(n, nf.K.back().size() + nf.W.back().size(), s);
    }
  }
  return nf;
}

std::vector<Series> lie_transform(const std::vector<Series>& f, const std::vector<Series>& W, const PhaseSpace& space,
                                  int order) {
  check_order(order);
  Triangle T(space, W, order);
  std::vector<Series> out;
  for (int n = 0; n <= order; ++n) {
    T.extend(static_cast<std::size_t>(n) < f.size() ? f[static_cast<std::size_t>(n)] : Series(space.symbols()));
    out.push_back(T.last());
  }
  return out;
}

}  // namespace deprit
