// The generic and the built-in attitude pipelines side by side (test_problem, test_models):
// their interchange documents, compared byte for byte, and their notation.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "deprit/io/json.hpp"
#include "deprit/model/gauge.hpp"
#include "deprit/model/problem.hpp"
#include "deprit/model/theory.hpp"

namespace deprit::test_support {

inline std::string generic_json(const Problem& p, int order, const std::string& gauge) {
  const Theory t = build_theory(p, order, {}, true, gauge);
  return write_series_json({t.symbols, named_series(t), {{"order", std::to_string(order)}, {"gauge", gauge}}});
}

inline std::string builtin_json(int order, Gauge gauge) {
  const attitude::Theory t = attitude::build_theory(order, gauge, {}, true);
  return write_series_json(
      {t.symbols, attitude::named_series(t), {{"order", std::to_string(order)}, {"gauge", to_string(gauge)}}});
}

// The problem's LaTeX notation is the attitude model's at every stage.
inline void expect_attitude_notation(const Problem& p) {
  for (int stage = 0; stage <= 2; ++stage) {
    const LatexNotation a = p.latex_notation(stage), b = attitude::latex_notation(stage);
    EXPECT_EQ(a.names, b.names) << stage;
    EXPECT_EQ(a.circle_angles, b.circle_angles) << stage;
    EXPECT_EQ(a.factor_order, b.factor_order) << stage;
  }
}

}  // namespace deprit::test_support
