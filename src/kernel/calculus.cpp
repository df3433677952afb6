#include "deprit/kernel/calculus.hpp"

#include <algorithm>
#include <deque>
#include <numeric>
#include <stdexcept>

#include "canonical.hpp"
#include "deprit/kernel/parallel.hpp"

namespace deprit {

using detail::Digits;

PhaseSpace::PhaseSpace(SymbolSetPtr symbols, const std::vector<std::pair<std::string, std::string>>& pairs)
    : symbols_(std::move(symbols)) {
  for (const auto& [q, p] : pairs) {
    CanonicalPair cp{symbols_->angle_index(q), symbols_->symbol_index(p)};
    for (const auto& other : pairs_)
      if (other.angle == cp.angle || other.momentum == cp.momentum)
        throw std::invalid_argument("canonical pair (" + q + ", " + p + ") reuses a coordinate or momentum");
    pairs_.push_back(cp);
  }
}

void PhaseSpace::declare_state_function(std::string_view name,
                                        const std::vector<std::pair<std::string, Series>>& derivatives) {
  StateFunction sf{symbols_->symbol_index(name), {}};
  for (const auto& other : state_functions_)
    if (other.symbol == sf.symbol)
      throw std::invalid_argument("state function '" + std::string(name) + "' declared twice");
  for (const auto& [p, d] : derivatives) {
    std::size_t m = symbols_->symbol_index(p);
    if (std::none_of(pairs_.begin(), pairs_.end(), [&](const CanonicalPair& c) { return c.momentum == m; }))
      throw std::invalid_argument("'" + p + "' is not a momentum of a canonical pair");
    require_same_symbols(d, Series(symbols_));
    // A state function is a function of the momenta, so are its derivatives; the chain
    // rule of partial_momentum relies on it.
    if (std::any_of(d.terms().begin(), d.terms().end(), [](const Term& t) { return t.key.trig != 0; }))
      throw std::invalid_argument("the derivative of state function '" + std::string(name) + "' with respect to '" + p +
                                  "' depends on the angles");
    sf.derivatives.emplace_back(m, d);
  }
  state_functions_.push_back(std::move(sf));

  // Consistency with c^2 + s^2 = 1 once both members of a circle pair are declared.
  if (auto circle = symbols_->circle_of(state_functions_.back().symbol)) {
    auto declared = [&](std::size_t s) {
      return std::any_of(state_functions_.begin(), state_functions_.end(),
                         [&](const StateFunction& f) { return f.symbol == s; });
    };
    if (declared(circle->cos_index) && declared(circle->sin_index)) {
      const Series c = Series::symbol(symbols_, symbols_->symbols()[circle->cos_index]);
      const Series s = Series::symbol(symbols_, symbols_->symbols()[circle->sin_index]);
      for (const auto& pair : pairs_) {
        Series check(symbols_);
        if (const Series* dc = state_derivative(circle->cos_index, pair.momentum)) check += c * *dc;
        if (const Series* ds = state_derivative(circle->sin_index, pair.momentum)) check += s * *ds;
        if (!check.is_zero())
          throw std::invalid_argument("state functions (" + symbols_->symbols()[circle->cos_index] + ", " +
                                      symbols_->symbols()[circle->sin_index] +
                                      ") violate d(c^2 + s^2)/d" + symbols_->symbols()[pair.momentum] + " = 0");
      }
    }
  }
}

const Series* PhaseSpace::state_derivative(std::size_t symbol, std::size_t momentum) const noexcept {
  for (const auto& sf : state_functions_)
    if (sf.symbol == symbol)
      for (const auto& [m, d] : sf.derivatives)
        if (m == momentum) return &d;
  return nullptr;
}

namespace {
// Calls block(begin, sin_begin, end) for each argument's terms, [begin, sin_begin) its
// cosines and [sin_begin, end) its sines: the terms are ordered by argument, cos before sin,
// then by monomial. The bounds of a block are found before it is passed on, so `block` may
// change its terms.
template <class Block>
void for_each_argument(const std::vector<Term>& terms, Block&& block) {
  for (std::size_t begin = 0; begin < terms.size();) {
    const std::int64_t argument = terms[begin].key.argument();
    std::size_t sin_begin = begin;
    while (sin_begin < terms.size() && terms[sin_begin].key.trig == Key::make_trig(argument, false)) ++sin_begin;
    std::size_t end = sin_begin;
    while (end < terms.size() && terms[end].key.trig == Key::make_trig(argument, true)) ++end;
    block(begin, sin_begin, end);
    begin = end;
  }
}
}  // namespace

Series partial_angle(const Series& f, std::size_t angle) {
  if (angle >= f.symbols()->angle_count()) throw std::invalid_argument("partial_angle: angle index out of range");
  std::vector<Term> out;
  out.reserve(f.size());
  // d/dθ cos(x) = -k sin(x), d/dθ sin(x) = k cos(x). The terms are ordered by argument, cos
  // before sin, then by monomial: the derivative keeps the order of the arguments and swaps
  // each argument's cos and sin blocks, so no sort is needed.
  const auto& terms = f.terms();
  auto derive = [&](std::size_t first, std::size_t last) {
    for (std::size_t i = first; i < last; ++i) {
      const Term& t = terms[i];
      const int k = t.key.multiplier(angle);
      if (k == 0) continue;
      Key key = t.key;
      key.trig ^= 1;
      out.push_back({key, t.key.is_sin() ? t.coef * Rational(k) : t.coef * Rational(-k)});
    }
  };
  for_each_argument(terms, [&](std::size_t begin, std::size_t sin_begin, std::size_t end) {
    derive(sin_begin, end);    // sin → cos, first
    derive(begin, sin_begin);  // cos → sin
  });
  return Series::from_canonical(f.symbols(), std::move(out));
}

Series partial_symbol(const Series& f, std::size_t symbol) {
  if (symbol >= f.symbols()->symbol_count()) throw std::invalid_argument("partial_symbol: symbol index out of range");
  detail::SeriesBuilder b(f.symbols(), f.size());
  for (const auto& t : f.terms()) {
    Digits d = detail::unpack_monomial(t.key);
    const int e = d[symbol];
    if (e == 0) continue;
    d[symbol] = e - 1;
    if (d[symbol] < -kDigitMax)
      throw std::overflow_error("exponent of '" + f.symbols()->symbols()[symbol] + "' would leave [-127, 127]");
    b.add(d, t.key.argument(), t.key.is_sin(), t.coef * Rational(e));
  }
  return b.finish();
}

namespace {
struct IntegerOverflow {};

// The chain rule in integers: f's coefficients as numerators over their common
// denominator D, each derivative term an integer multiple of one, accumulated in 128 bits
// (a Rational product and sum per term, with their gcds, cost several times more). Throws
// IntegerOverflow when D, a numerator or a sum leaves its range.
class IntegerBuilder {
 public:
  IntegerBuilder(const SymbolSetPtr& symbols, std::size_t expected) : symbols_(symbols), map_(expected) {}
  // A key with a canonical trigonometric word and a monomial of digits d, maybe unreduced.
  void add(const Key& key, const Digits& d, int128 coef) {
    if (coef == 0) return;
    auto accumulate = [&](int128& acc, int128 c) {
      if (__builtin_add_overflow(acc, c, &acc)) throw IntegerOverflow{};
    };
    const auto& circles = symbols_->circle_pairs();
    if (detail::is_reduced(d, circles)) {
      accumulate(map_[key], coef);
      return;
    }
    detail::reduce_circles(key, d, circles, 0, 1, [&](const Key& k, std::int64_t f) {
      int128 c;
      if (__builtin_mul_overflow(coef, static_cast<int128>(f), &c)) throw IntegerOverflow{};
      accumulate(map_[k], c);
    });
  }
  Series finish(int128 D) {
    std::vector<Term> terms;
    terms.reserve(map_.size());
    map_.for_each([&](const Key& k, int128 v) {
      if (v != 0) terms.push_back({k, Rational::fraction(v, D)});
    });
    std::sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) { return a.key < b.key; });
    return Series::from_canonical(symbols_, std::move(terms));
  }

 private:
  SymbolSetPtr symbols_;
  detail::KeyMap<int128> map_;
};

}  // namespace

Series partial_momentum(const Series& f, std::size_t momentum, const PhaseSpace& space) {
  require_same_symbols(f, Series(space.symbols()));
  // ∂f/∂p = (explicit ∂f/∂p) + Σ_s ∂f/∂s · ∂s/∂p over the state functions s.
  const std::size_t n = f.symbols()->symbol_count();
  // The explicit part and the chain terms in one pass. A state derivative is free of the
  // angles (declare_state_function), a sum of monomials — usually one or two: for a circle
  // pair c = x/p, s = √(1 − c²), in the circle basis ∂s/∂p = c²/(p s) = (1/s − s)/p. Each
  // term of f gives one term per monomial of each state derivative, its key moved by a fixed
  // shift of the packed digits (the trigonometric word is unchanged, hence canonical).
  struct Chain {
    std::size_t symbol;                              // differentiated: the momentum or a state function
    Rational coef;                                   // of the monomial (1 for the momentum)
    std::vector<std::pair<std::size_t, int>> moves;  // (digit, change) of the exponents
    std::array<std::int64_t, kMonomialWords> shift;  // the same on the packed key
  };
  std::vector<Chain> chains;
  auto add_chain = [&](std::size_t symbol, const Rational& coef, Digits change) {
    change[symbol] -= 1;
    Chain c{symbol, coef, {}, {}};
    for (std::size_t i = 0; i < n; ++i)
      if (change[i] != 0) c.moves.push_back({i, change[i]});
    c.shift = detail::pack_monomial(change);
    chains.push_back(std::move(c));
  };
  add_chain(momentum, Rational(1), Digits{});
  for (std::size_t s = 0; s < n; ++s)
    if (s != momentum)
      if (const Series* d = space.state_derivative(s, momentum))
        for (const auto& t : d->terms()) add_chain(s, t.coef, detail::unpack_monomial(t.key));
  // add(key, digits, term index, c, e): the term's coefficient times c·e.
  auto chain = [&](auto&& add) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Term& t = f.terms()[i];
      const Digits d = detail::unpack_monomial(t.key);
      for (const auto& c : chains) {
        const int e = d[c.symbol];
        if (e == 0) continue;
        Digits moved = d;
        for (const auto& [digit, change] : c.moves) {
          moved[digit] += change;
          if (moved[digit] > kDigitMax || moved[digit] < -kDigitMax)
            throw std::overflow_error("exponent of '" + f.symbols()->symbols()[digit] + "' would leave [-127, 127]");
        }
        Key k = t.key;
        for (std::size_t w = 0; w < kMonomialWords; ++w) k.mono[w] += c.shift[w];
        add(k, moved, i, c.coef, e);
      }
    }
  };
  Series result(f.symbols());
  // In integers over the common denominator (64-bit numerators, else 128-bit ones), else in
  // rationals.
  auto in_integers = [&](const auto& nums, int128 D) {
    try {
      IntegerBuilder b(f.symbols(), 2 * f.size());
      chain([&](const Key& k, const Digits& d, std::size_t i, const Rational& c, int e) {
        int128 v;
        if (__builtin_mul_overflow(static_cast<int128>(nums[i]), static_cast<int128>(c.small_num()) * e, &v))
          throw IntegerOverflow{};
        b.add(k, d, v);
      });
      result = b.finish(D);
      return true;
    } catch (const IntegerOverflow&) {
      return false;
    }
  };
  bool done = false;
  if (std::all_of(chains.begin(), chains.end(), [](const Chain& c) { return c.coef.is_integer() && c.coef.is_small(); })) {
    std::vector<std::int64_t> nums;
    std::int64_t D;
    if (detail::integer_numerators(f, nums, D)) done = in_integers(nums, D);
    std::vector<int128> wide;
    int128 wide_D;
    if (!done && detail::integer_numerators_128(f, wide, wide_D)) done = in_integers(wide, wide_D);
  }
  if (!done) {
    detail::SeriesBuilder b(f.symbols(), 2 * f.size());
    chain([&](const Key& k, const Digits& d, std::size_t i, const Rational& c, int e) {
      b.add_unreduced(k, d, f.terms()[i].coef * c * Rational(e));
    });
    result = b.finish();
  }
  return result;
}

Series poisson_bracket(const Series& f, const Series& g, const PhaseSpace& space) {
  const BracketTerm t{&f, &g, Rational(1)};
  return bracket_sum(std::span<const BracketTerm>(&t, 1), space);
}

Gradient::Gradient(Series f, const PhaseSpace& space)
    : f_(std::move(f)),
      space_(&space),
      dq_(space.pairs().size()),
      dp_(space.pairs().size()),
      once_(new std::once_flag[2 * space.pairs().size()]) {
  require_same_symbols(f_, Series(space.symbols()));
}

const Series& Gradient::dq(std::size_t pair) const {
  if (pair >= dq_.size()) throw std::out_of_range("Gradient::dq: no such canonical pair");
  std::call_once(once_[2 * pair], [&] { dq_[pair] = partial_angle(f_, space_->pairs()[pair].angle); });
  return *dq_[pair];
}

const Series& Gradient::dp(std::size_t pair) const {
  if (pair >= dp_.size()) throw std::out_of_range("Gradient::dp: no such canonical pair");
  std::call_once(once_[2 * pair + 1], [&] { dp_[pair] = partial_momentum(f_, space_->pairs()[pair].momentum, *space_); });
  return *dp_[pair];
}

// Below this many terms to differentiate a second thread costs more than it saves.
// (About 60 ns a term on the reference host, against the region cost measured by the pool.)
static std::size_t parallel_derivative_terms() {
  static const std::size_t n = parallel_min_units(61);
  return n;
}
static bool many_derivative_terms(std::size_t terms) { return parallel_worth(terms, 61, parallel_derivative_terms); }

Series bracket_sum(std::span<const GradientBracket> terms, const PhaseSpace& space) {
  // Each bracket contributes factor (∂f/∂q ∂g/∂p − ∂f/∂p ∂g/∂q) for every canonical pair; a
  // momentum derivative is only asked for when its partner angle derivative is not zero.
  // The derivatives are computed on first use; those of a large sum are computed first, on
  // all cores (the momentum derivatives, chain rules through the state functions, are the
  // costly ones).
  using Derivative = std::pair<const Gradient*, std::size_t>;  // (function, canonical pair)
  auto compute = [](std::vector<Derivative>& jobs, auto&& derivative) {
    std::sort(jobs.begin(), jobs.end());
    jobs.erase(std::unique(jobs.begin(), jobs.end()), jobs.end());
    std::size_t terms = 0;
    for (const auto& [g, k] : jobs) terms += g->series().size();
    parallel_for(jobs.size(), !many_derivative_terms(terms) ? 1 : hardware_threads(),
                 [&](std::size_t j) { derivative(*jobs[j].first, jobs[j].second); });
  };
  std::vector<Derivative> angle_derivatives, momentum_derivatives;
  for (const auto& t : terms) {
    if (t.factor.is_zero() || t.f->series().is_zero() || t.g->series().is_zero()) continue;
    for (std::size_t k = 0; k < space.pairs().size(); ++k) {
      angle_derivatives.push_back({t.f, k});
      angle_derivatives.push_back({t.g, k});
    }
  }
  compute(angle_derivatives, [](const Gradient& g, std::size_t k) { g.dq(k); });
  for (const auto& t : terms) {
    if (t.factor.is_zero() || t.f->series().is_zero() || t.g->series().is_zero()) continue;
    for (std::size_t k = 0; k < space.pairs().size(); ++k) {
      if (!t.f->dq(k).is_zero()) momentum_derivatives.push_back({t.g, k});
      if (!t.g->dq(k).is_zero()) momentum_derivatives.push_back({t.f, k});
    }
  }
  compute(momentum_derivatives, [](const Gradient& g, std::size_t k) { g.dp(k); });
  std::vector<ProductTerm> products;
  for (const auto& t : terms) {
    if (t.factor.is_zero() || t.f->series().is_zero() || t.g->series().is_zero()) continue;
    for (std::size_t k = 0; k < space.pairs().size(); ++k) {
      if (!t.f->dq(k).is_zero() && !t.g->dp(k).is_zero()) products.push_back({&t.f->dq(k), &t.g->dp(k), t.factor});
      if (!t.g->dq(k).is_zero() && !t.f->dp(k).is_zero()) products.push_back({&t.f->dp(k), &t.g->dq(k), -t.factor});
    }
  }
  if (products.empty()) return Series(space.symbols());
  return sum_of_products(products);
}

Series bracket_sum(std::span<const BracketTerm> terms, const PhaseSpace& space) {
  std::deque<Gradient> gradients;  // stable addresses
  std::vector<GradientBracket> brackets;
  for (const auto& t : terms) {
    require_same_symbols(*t.f, *t.g);
    const Gradient& f = gradients.emplace_back(*t.f, space);
    const Gradient& g = gradients.emplace_back(*t.g, space);
    brackets.push_back({&f, &g, t.factor});
  }
  return bracket_sum(brackets, space);
}

Series average_over(const Series& f, std::size_t angle) {
  if (angle >= f.symbols()->angle_count()) throw std::invalid_argument("average_over: angle index out of range");
  std::vector<Term> kept;
  for (const auto& t : f.terms())
    if (t.key.multiplier(angle) == 0) kept.push_back(t);
  return Series::from_canonical(f.symbols(), std::move(kept));
}

bool depends_on_angle(const Series& f, std::size_t angle) {
  if (angle >= f.symbols()->angle_count()) throw std::invalid_argument("depends_on_angle: angle index out of range");
  return std::any_of(f.terms().begin(), f.terms().end(), [&](const Term& t) { return t.key.multiplier(angle) != 0; });
}

Series periodic_part(const Series& f, std::size_t angle) {
  if (angle >= f.symbols()->angle_count()) throw std::invalid_argument("periodic_part: angle index out of range");
  std::vector<Term> kept;
  for (const auto& t : f.terms())
    if (t.key.multiplier(angle) != 0) kept.push_back(t);
  return Series::from_canonical(f.symbols(), std::move(kept));
}

Series antiderivative(Series f, std::size_t angle) {
  if (angle >= f.symbols()->angle_count()) throw std::invalid_argument("antiderivative: angle index out of range");
  const SymbolSetPtr symbols = f.symbols();
  std::vector<Term> terms = std::move(f).release();
  // ∫cos(x) dθ = sin(x)/k, ∫sin(x) dθ = −cos(x)/k. As in partial_angle, each argument's cos
  // and sin blocks swap places (the sin block, now cosines, first), so no sort is needed.
  for_each_argument(terms, [&](std::size_t begin, std::size_t sin_begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      Term& t = terms[i];
      const int k = t.key.multiplier(angle);
      if (k == 0)
        throw std::domain_error("antiderivative over '" + symbols->angles()[angle] +
                                "' of a series whose average over it is not zero");
      t.coef /= Rational(t.key.is_sin() ? -k : k);
      t.key.trig ^= 1;
    }
    const auto first = terms.begin();
    std::rotate(first + static_cast<std::ptrdiff_t>(begin), first + static_cast<std::ptrdiff_t>(sin_begin),
                first + static_cast<std::ptrdiff_t>(end));
  });
  return Series::from_canonical(symbols, std::move(terms));
}

}  // namespace deprit
