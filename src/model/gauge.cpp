#include "deprit/model/gauge.hpp"

#include <stdexcept>

namespace deprit {

Gauge parse_gauge(const std::string& name) {
  if (name == "zero-mean") return Gauge::zero_mean;
  if (name == "paper") return Gauge::paper;
  throw std::invalid_argument("unknown gauge '" + name + "' (expected zero-mean or paper)");
}

std::string to_string(Gauge gauge) { return gauge == Gauge::paper ? "paper" : "zero-mean"; }

namespace attitude {
GaugeRule first_transformation_gauge(Gauge gauge, std::size_t mu) {
  if (gauge == Gauge::zero_mean) return {};
  // φ_1 = φ_2 = 0 and this φ_3 are what K_{0,1} … K_{0,4} of (3.5) pin down.
  return [mu](int m, const Series& W) { return m == 3 ? even_harmonics_at_zero(W, mu) : Series(W.symbols()); };
}
}  // namespace attitude

}  // namespace deprit
