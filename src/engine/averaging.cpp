#include "deprit/engine/averaging.hpp"

#include <stdexcept>

namespace deprit {

namespace {
std::size_t momentum_of(const PhaseSpace& space, std::size_t angle) {
  for (const auto& p : space.pairs())
    if (p.angle == angle) return p.momentum;
  throw std::invalid_argument("angle '" + space.symbols()->angles()[angle] + "' has no conjugate momentum");
}

Rational factorial_ratio(int top, int bottom) {  // top! / bottom!, top >= bottom
  Rational r(1);
  for (int i = bottom + 1; i <= top; ++i) r *= Rational(i);
  return r;
}
}  // namespace

AveragingStage average_angle(const std::vector<Series>& H, std::size_t angle, const PhaseSpace& space, int order,
                             const GaugeRule& gauge, const Progress& progress) {
  if (order < 0) throw std::invalid_argument("the order of an averaging stage must be non-negative");
  const std::size_t p = momentum_of(space, angle);
  const std::string& name = space.symbols()->angles()[angle];

  int r = 0;
  Series omega(space.symbols());
  for (; r < static_cast<int>(H.size()); ++r) {
    const Series& h = H[static_cast<std::size_t>(r)];
    if (!partial_angle(h, angle).is_zero())
      throw std::invalid_argument("averaging over '" + name + "': H_" + std::to_string(r) +
                                  " depends on the angle before any term drives its elimination");
    omega = -partial_momentum(h, p, space);
    if (!omega.is_zero()) break;
    for (const auto& other : H)
      if (!poisson_bracket(h, other, space).is_zero())
        throw std::invalid_argument("averaging over '" + name + "': H_" + std::to_string(r) +
                                    " neither drives the elimination (zero frequency) nor is inert");
  }
  if (r == static_cast<int>(H.size()))
    throw std::invalid_argument("averaging over '" + name + "': no term of the Hamiltonian has a frequency along it");
  if (r > order) throw std::invalid_argument("averaging over '" + name + "': the order is below the driving term");

  std::vector<Series> G;
  for (std::size_t m = static_cast<std::size_t>(r); m < H.size(); ++m) {
    const int j = static_cast<int>(m) - r;
    G.push_back(H[m] / factorial_ratio(static_cast<int>(m), j));
  }
  HomologicalSolver solver(angle, omega, gauge);
  Progress shifted;
  if (progress) shifted = [&](int k, std::size_t terms, double s) { progress(k + r, terms, s); };
  NormalForm nf = deprit_normal_form(G, space, solver, order - r, shifted);

  AveragingStage stage{{}, std::move(nf.W), r, omega};
  for (int m = 0; m < r; ++m) stage.K.push_back(H[static_cast<std::size_t>(m)]);
  for (std::size_t j = 0; j < nf.K.size(); ++j)
    stage.K.push_back(nf.K[j] * factorial_ratio(static_cast<int>(j) + r, static_cast<int>(j)));
  return stage;
}

}  // namespace deprit
