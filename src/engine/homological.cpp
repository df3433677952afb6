#include "deprit/engine/homological.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "deprit/kernel/calculus.hpp"

namespace deprit {

Series even_harmonics_at_zero(const Series& f, std::size_t angle) {
  if (angle >= f.symbols()->angle_count()) throw std::invalid_argument("even_harmonics_at_zero: no such angle");
  // cos(a + kθ) and sin(a + kθ) at θ = 0 and θ = π: cos a, sin a for even k; they cancel for odd k.
  std::vector<TermSpec> out;
  for (const auto& term : f.terms()) {
    TermSpec t = f.unpack(term);
    if (angle < t.multipliers.size()) {
      if (t.multipliers[angle] % 2 != 0) continue;
      t.multipliers[angle] = 0;
    }
    out.push_back(std::move(t));
  }
  return Series(f.symbols(), out);
}

HomologicalSolver::HomologicalSolver(std::size_t angle, Series omega, GaugeRule gauge)
    : angle_(angle), omega_(std::move(omega)), gauge_(std::move(gauge)) {
  if (omega_.size() != 1 || omega_.terms()[0].key.trig != 0)
    throw std::invalid_argument("homological solver: the frequency ω must be a single monomial free of the angles");
  if (angle_ >= omega_.symbols()->angle_count()) throw std::invalid_argument("homological solver: no such angle");
  omega_exponents_ = omega_.unpack(omega_.terms()[0]).exponents;
}

HomologicalSolution HomologicalSolver::solve(const Series& known, int m) const {
  const Rational& c = omega_.terms()[0].coef;
  Series K = average_over(known, angle_);
  // W = (1/ω) ∫ (K − H̃) dθ = −(1/ω) ∫ (periodic part of H̃) dθ
  Series W = divide_by_monomial(antiderivative(periodic_part(known, angle_), angle_), omega_exponents_) *
             (Rational(-1) / c);
  if (gauge_) {
    Series phi = gauge_(m, W);
    if (!partial_angle(phi, angle_).is_zero())
      throw std::logic_error("homological solver: the gauge rule's phi_" + std::to_string(m) +
                             " depends on the eliminated angle, so it is not in the kernel of L0");
    W += phi;
  }
  return {std::move(K), std::move(W)};
}

Series HomologicalSolver::apply(const Series& f) const {
  return multiply_by_monomial(partial_angle(f, angle_), omega_exponents_) * omega_.terms()[0].coef;
}

}  // namespace deprit
