#include "deprit/numerics/theory_layout.hpp"

#include "deprit/model/problem.hpp"

namespace deprit {

TheoryLayout layout_of(const Problem& problem) {
  TheoryLayout layout;
  for (const auto& [angle, momentum] : problem.pairs) {
    layout.angles.push_back(angle);
    layout.momenta.push_back(momentum);
  }
  layout.stages = static_cast<int>(problem.plan.size());
  if (problem.symbols) layout.series_angles = problem.symbols->angles();
  return layout;
}

}  // namespace deprit
