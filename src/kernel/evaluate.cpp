#include "deprit/kernel/evaluate.hpp"

namespace deprit {

namespace {
// (c + i s)^k for integer k, exactly: the cosine and sine of k θ.
std::pair<Rational, Rational> multiple_angle(const RationalAngle& a, int k) {
  Rational c(1), s(0);
  Rational bc = a.cos, bs = k < 0 ? -a.sin : a.sin;
  for (unsigned e = static_cast<unsigned>(k < 0 ? -k : k); e != 0; e >>= 1) {
    if (e & 1u) {
      Rational nc = c * bc - s * bs;
      s = c * bs + s * bc;
      c = std::move(nc);
    }
    if (e > 1) {
      Rational nc = bc * bc - bs * bs;
      bs = Rational(2) * bc * bs;
      bc = std::move(nc);
    }
  }
  return {c, s};
}
}  // namespace

Rational evaluate_exact(const Series& f, std::span<const Rational> symbol_values,
                        std::span<const RationalAngle> angle_values) {
  const auto& syms = *f.symbols();
  if (symbol_values.size() != syms.symbol_count() || angle_values.size() != syms.angle_count())
    throw std::invalid_argument("evaluate_exact: expected " + std::to_string(syms.symbol_count()) + " symbol and " +
                                std::to_string(syms.angle_count()) + " angle values");
  for (std::size_t j = 0; j < angle_values.size(); ++j)
    if (!(angle_values[j].cos * angle_values[j].cos + angle_values[j].sin * angle_values[j].sin == Rational(1)))
      throw std::domain_error("evaluate_exact: cos^2 + sin^2 != 1 for angle '" + syms.angles()[j] + "'");
  for (const auto& p : syms.circle_pairs()) {
    const Rational& c = symbol_values[p.cos_index];
    const Rational& s = symbol_values[p.sin_index];
    if (!(c * c + s * s == Rational(1)))
      throw std::domain_error("evaluate_exact: " + syms.symbols()[p.cos_index] + "^2 + " +
                              syms.symbols()[p.sin_index] + "^2 != 1");
  }
  Rational total(0);
  for (const auto& term : f.terms()) {
    TermSpec t = f.unpack(term);
    Rational v = t.coef;
    for (std::size_t i = 0; i < t.exponents.size(); ++i) {
      if (t.exponents[i] == 0) continue;
      if (t.exponents[i] < 0 && symbol_values[i].is_zero())
        throw std::domain_error("evaluate_exact: '" + syms.symbols()[i] + "' is zero but appears with a negative power");
      v *= pow(symbol_values[i], t.exponents[i]);
    }
    Rational c(1), s(0);  // cos and sin of the argument, by the addition formulas
    for (std::size_t j = 0; j < t.multipliers.size(); ++j) {
      if (t.multipliers[j] == 0) continue;
      auto [cj, sj] = multiple_angle(angle_values[j], t.multipliers[j]);
      Rational nc = c * cj - s * sj;
      s = s * cj + c * sj;
      c = std::move(nc);
    }
    total += v * (t.is_sin ? s : c);
  }
  return total;
}

void evaluate_columns(const Series& f, std::span<const double* const> columns, std::size_t count, double* result) {
  const std::size_t ns = f.symbols()->symbol_count(), na = f.symbols()->angle_count();
  if (columns.size() != ns + na)
    throw std::invalid_argument("evaluate_columns: " + std::to_string(columns.size()) + " columns for " +
                                std::to_string(ns) + " symbols and " + std::to_string(na) + " angles");
  const SeriesEvaluator<double> evaluator({&f});
  std::vector<double> s(ns), a(na);
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t i = 0; i < ns; ++i) s[i] = columns[i][k];
    for (std::size_t j = 0; j < na; ++j) a[j] = columns[ns + j][k];
    result[k] = evaluator(s, a)[0];
  }
}

}  // namespace deprit
