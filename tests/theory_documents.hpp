// The interchange documents of a generic and of the built-in attitude theory, for comparing
// the two pipelines byte for byte (test_problem, test_models).
#pragma once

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

}  // namespace deprit::test_support
