#include "deprit/engine/transformation.hpp"

#include <stdexcept>

#include "triangle_table.hpp"

namespace deprit {

using detail::check_order;
using detail::Triangle;

namespace {
Triangle::FirstBracket coordinate_bracket(CanonicalCoordinate xi, const PhaseSpace& space) {
  if (xi.pair >= space.pairs().size()) throw std::invalid_argument("no such canonical pair");
  // {q, W} = ∂W/∂p and {p, W} = −∂W/∂q: derivatives the generator's brackets need too.
  const std::size_t pair = xi.pair;
  if (xi.kind == CanonicalCoordinate::angle) return [pair](const Gradient& W) { return W.dp(pair); };
  return [pair](const Gradient& W) { return -W.dq(pair); };
}
}  // namespace

std::vector<Gradient> generator_gradients(const std::vector<Series>& W, const PhaseSpace& space) {
  std::vector<Gradient> g;
  g.reserve(W.size());
  for (const auto& w : W) g.emplace_back(w, space);
  return g;
}

std::vector<Series> direct_transformation(CanonicalCoordinate xi, const std::vector<Series>& W, const PhaseSpace& space,
                                          int order) {
  return direct_transformation(xi, generator_gradients(W, space), space, order);
}

std::vector<Series> inverse_transformation(CanonicalCoordinate xi, const std::vector<Series>& W,
                                           const PhaseSpace& space, int order) {
  return inverse_transformation(xi, generator_gradients(W, space), space, order);
}

std::vector<Series> direct_transformation(CanonicalCoordinate xi, const std::vector<Gradient>& W,
                                          const PhaseSpace& space, int order,
                                          const BetweenOrders& between_orders) {
  check_order(order);
  Triangle T(space, W, order, coordinate_bracket(xi, space));
  T.extend(Series(space.symbols()));  // ξ itself, never used as a series
  std::vector<Series> out;
  for (int n = 1; n <= order; ++n) {
    T.extend(Series(space.symbols()));
    out.push_back(T.last());
    if (between_orders) between_orders();
  }
  return out;
}

std::vector<Series> inverse_transformation(CanonicalCoordinate xi, const std::vector<Gradient>& W,
                                           const PhaseSpace& space, int order,
                                           const BetweenOrders& between_orders) {
  check_order(order);
  // G = ξ + Σ εⁿ/n! G_n in the old variables must transform into ξ′ exactly: each unknown
  // input G_n = T[0][n] is chosen to make T[n][0] vanish; it enters the diagonal at row 0.
  Triangle T(space, W, order, coordinate_bracket(xi, space));
  T.extend(Series(space.symbols()));
  std::vector<Series> out;
  for (int n = 1; n <= order; ++n) {
    T.extend(Series(space.symbols()));
    const Series G = -T.last();
    T.correct(G, 0);
    out.push_back(G);
    if (between_orders) between_orders();
  }
  return out;
}

Series transformation_delta(CanonicalCoordinate xi, const std::vector<Gradient>& W, const PhaseSpace& space, int order,
                            bool direct, const BetweenOrders& between_orders) {
  const auto terms = direct ? direct_transformation(xi, W, space, order, between_orders)
                            : inverse_transformation(xi, W, space, order, between_orders);
  Series delta(space.symbols());
  Rational factorial(1);
  for (std::size_t n = 0; n < terms.size(); ++n) {
    factorial *= Rational(static_cast<std::int64_t>(n + 1));
    delta += terms[n] / factorial;
  }
  return delta;
}

}  // namespace deprit
