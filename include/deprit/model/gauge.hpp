// The generator gauges the attitude theory offers (issue 3; docs/errata.md, docs/engine.md).
//
// The homological equation of each stage fixes the generator term W_m only up to a
// function φ_m free of the eliminated angle. The double-averaged Hamiltonian (3.7) and the
// frequencies (3.9) do not depend on that choice; K_{0,m≥4} of (3.5) and the transformation
// equations do.
#pragma once

#include <cstddef>
#include <string>

#include "deprit/engine/homological.hpp"

namespace deprit {

enum class Gauge {
  zero_mean,  // "zero-mean": φ_m = 0 in both stages
  // "paper": the first transformation's generator that the printed (3.5) implies — zero mean
  // except φ_3 = ½[W_3(μ = 0) + W_3(μ = π)], the value at μ = 0 of W_3's even harmonics,
  // which gives the n²κ cos 2ℓ′ term of K_{0,4}. The paper states no rule, none uniform in m
  // gives this generator (docs/errata.md), and (3.5) says nothing beyond W_3: from W_4 on,
  // and in the second transformation, it is zero mean.
  paper,
};

Gauge parse_gauge(const std::string& name);  // "zero-mean" or "paper"; std::invalid_argument otherwise
std::string to_string(Gauge gauge);

namespace attitude {
// The gauge rule of the first transformation (the averaging over the angle mu).
GaugeRule first_transformation_gauge(Gauge gauge, std::size_t mu);
}  // namespace attitude

}  // namespace deprit
