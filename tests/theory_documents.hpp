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

// The paper's notation, typed from (3.5), (3.7) and (3.9): stage 0 the osculating variables,
// 1 those after the first transformation (primes), 2 the double-averaged ones; M and J change
// only in the first transformation and N in neither.
inline LatexNotation papers_notation(int stage) {
  const std::string p1 = stage >= 1 ? "'" : "", p2 = stage == 2 ? "''" : p1;
  LatexNotation n;
  n.names = {{"M", "M" + p1},     {"N", "N"},         {"L", "L" + p2},   {"n", "n"},
             {"kappa", "\\kappa"}, {"a1", "a_1"},      {"a3", "a_3"},     {"ell", "\\ell" + p2},
             {"mu", "\\mu" + p2},  {"nu", "\\nu" + p2}};
  n.circle_angles = {{"cI", "I" + p2}, {"cJ", "J" + p1}};
  n.factor_order = {"kappa", "a1", "a3", "n", "M", "N", "L"};
  return n;
}

// The problem's LaTeX notation is the paper's at every stage (and so is the built-in
// attitude::latex_notation, which the model file gives).
inline void expect_attitude_notation(const Problem& p) {
  for (int stage = 0; stage <= 2; ++stage) {
    const LatexNotation a = p.latex_notation(stage), b = papers_notation(stage), c = attitude::latex_notation(stage);
    EXPECT_EQ(a.names, b.names) << stage;
    EXPECT_EQ(a.circle_angles, b.circle_angles) << stage;
    EXPECT_EQ(a.factor_order, b.factor_order) << stage;
    EXPECT_EQ(c.names, b.names) << stage;
    EXPECT_EQ(c.circle_angles, b.circle_angles) << stage;
    EXPECT_EQ(c.factor_order, b.factor_order) << stage;
  }
}

}  // namespace deprit::test_support
