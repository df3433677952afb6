#include "deprit/engine/triangle.hpp"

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
  NormalForm nf;
  Triangle T(space, nf.W, order, {}, hardware_threads());
  T.extend(H_at(0));
  nf.K.push_back(H_at(0));
  for (int n = 1; n <= order; ++n) {
    const auto start = std::chrono::steady_clock::now();
    T.extend(H_at(n));  // with W_n = 0 for now: the last entry is H̃_n
    HomologicalSolution sol = solver.solve(T.last(), n);
    const Series L0W = solver.apply(sol.W);
    if (!(poisson_bracket(H_at(0), sol.W, space) == L0W))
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
