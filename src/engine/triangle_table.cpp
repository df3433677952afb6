#include "triangle_table.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "deprit/kernel/parallel.hpp"

namespace deprit::detail {

Rational choose(int n, int k) {
  Rational r(1);
  for (int i = 1; i <= k; ++i) r = r * Rational(n - k + i) / Rational(i);
  return r;
}

void check_order(int order) {
  if (order < 0) throw std::invalid_argument("the order of a Lie transform must be non-negative");
}

namespace {
// γ_i = Σ_{i'≥i} c_{i'} for i = 0 … n + 1: the weight with which the brackets of row i
// reach the combination, since each entry is the one below it plus its own brackets.
std::vector<Rational> carried(const std::vector<Rational>& c) {
  std::vector<Rational> g(c.size() + 1, Rational(0));
  for (std::size_t i = c.size(); i-- > 0;) g[i] = g[i + 1] + c[i];
  return g;
}
bool all_zero(const std::vector<Rational>& w) {
  return std::all_of(w.begin(), w.end(), [](const Rational& x) { return x.is_zero(); });
}
// The combination of diagonal n − 1 − k that a combination c of diagonal n brackets with
// W_{k+1}: row r weighs γ_{r+1} C(n − 1 − r, k).
std::vector<Rational> through_generator(const std::vector<Rational>& gamma, int n, int k) {
  const int d = n - 1 - k;
  std::vector<Rational> w(static_cast<std::size_t>(d + 1));
  for (int r = 0; r <= d; ++r) w[static_cast<std::size_t>(r)] = gamma[static_cast<std::size_t>(r + 1)] * choose(n - 1 - r, k);
  return w;
}
std::vector<Rational> first_column(int n) {  // T[n][0]
  std::vector<Rational> w(static_cast<std::size_t>(n + 1), Rational(0));
  w.back() = Rational(1);
  return w;
}
}  // namespace

std::size_t Triangle::parallel_diagonal_pairs() {
  static const std::size_t n = parallel_min_units(15);
  return n;
}

Triangle::Triangle(const PhaseSpace& space, const std::vector<Series>& W, int horizon, FirstBracket first_bracket,
                   std::size_t threads)
    : space_(space),
      W_(&W),
      horizon_(horizon),
      first_bracket_(std::move(first_bracket)),
      threads_(std::max<std::size_t>(threads, 1)) {}

Triangle::Triangle(const PhaseSpace& space, const std::vector<Gradient>& W, int horizon, FirstBracket first_bracket)
    : space_(space), shared_(&W), horizon_(horizon), first_bracket_(std::move(first_bracket)), threads_(1) {}

const Gradient& Triangle::generator(std::size_t k) const {
  if (shared_) return (*shared_)[k];
  while (W_gradients_.size() <= k) W_gradients_.emplace_back((*W_)[W_gradients_.size()], space_);
  return W_gradients_[k];
}

std::vector<Triangle::Weights> Triangle::plan(int n) const {
  // From the top down: each diagonal needs its own first-column entry and, for every
  // generator term W_{k+1} that may be non-zero, one combination per combination of the
  // diagonal k + 1 above it.
  std::vector<std::vector<Weights>> need(static_cast<std::size_t>(horizon_ + 1));
  auto add = [](std::vector<Weights>& set, Weights w) {
    if (!all_zero(w) && std::find(set.begin(), set.end(), w) == set.end()) set.push_back(std::move(w));
  };
  for (int D = horizon_; D >= n; --D) {
    auto& here = need[static_cast<std::size_t>(D)];
    add(here, first_column(D));
    if (here.size() > kMaxCombinations) return {};  // whole, and so is everything below
    if (D == n) return here;
    for (const auto& c : here) {
      const auto gamma = carried(c);
      for (int k = 0; D - 1 - k >= n; ++k)
        if (may_be_nonzero(static_cast<std::size_t>(k)))
          add(need[static_cast<std::size_t>(D - 1 - k)], through_generator(gamma, D, k));
    }
  }
  return {};
}

void Triangle::extend(Series input) {
  const int n = static_cast<int>(diagonals_.size());
  if (n > horizon_)
    throw std::logic_error("Deprit triangle: diagonal " + std::to_string(n) + " is beyond the horizon " +
                           std::to_string(horizon_));
  for (std::size_t k = 0; k < std::min<std::size_t>(known(), static_cast<std::size_t>(n)); ++k) generator(k);
  const std::vector<Weights> needed = n == 0 ? std::vector<Weights>{} : plan(n);
  Diagonal& d = diagonals_.emplace_back();
  if (needed.empty()) {
    d.entries.emplace_back(std::move(input), space_);
    extend_whole(n);
  } else {
    d.whole = false;
    extend_combinations(n, needed, input);
  }
}

void Triangle::extend_whole(int n) {
  Diagonal& d = diagonals_.back();
  // Only diagonals of many term pairs get more threads.
  std::size_t pairs = 0;
  for (int i = 1; i <= n; ++i)
    for (int k = 0; k <= n - i && static_cast<std::size_t>(k) < known(); ++k) {
      const Diagonal& low = diagonals_[static_cast<std::size_t>(n - 1 - k)];
      if (!low.whole)
        throw std::logic_error("Deprit triangle: diagonal " + std::to_string(n) + " is needed whole but diagonal " +
                               std::to_string(n - 1 - k) + " was not");
      pairs += low.entries[static_cast<std::size_t>(i - 1)].series().size() *
               generator(static_cast<std::size_t>(k)).series().size();
    }
  std::vector<Series> sums(static_cast<std::size_t>(n), Series(space_.symbols()));  // entry i at i − 1
  parallel_for(sums.size(), !parallel_worth(pairs, 15, parallel_diagonal_pairs) ? 1 : threads_, [&](std::size_t k) {
    const int i = static_cast<int>(k) + 1;
    sums[k] = brackets(i, n - i);
  });
  for (int i = 1; i <= n; ++i) {
    const auto row = static_cast<std::size_t>(i);
    Series e = std::move(sums[row - 1]);
    e += d.entries[row - 1].series();
    if (i == 1 && first_bracket_ && static_cast<std::size_t>(n - 1) < known())
      e += first_bracket_(generator(static_cast<std::size_t>(n - 1)));  // C(n − 1, n − 1) = 1
    d.entries.emplace_back(std::move(e), space_);
  }
}

// Σ_k C(j, k) {T[i−1][j−k], W_k} over the generator terms known so far, except the first
// bracket {ξ, W_j} of a coordinate (added by extend_whole).
Series Triangle::brackets(int i, int j) const {
  const int n = i + j;
  std::vector<GradientBracket> terms;
  for (int k = 0; k <= j && static_cast<std::size_t>(k) < known(); ++k) {
    if (i == 1 && j - k == 0 && first_bracket_) continue;
    const Diagonal& low = diagonals_[static_cast<std::size_t>(n - 1 - k)];
    terms.push_back({&low.entries[static_cast<std::size_t>(i - 1)], &generator(static_cast<std::size_t>(k)), choose(j, k)});
  }
  return terms.empty() ? Series(space_.symbols()) : bracket_sum(terms, space_);
}

void Triangle::extend_combinations(int n, const std::vector<Weights>& needed, const Series& input) {
  // About the term pairs of one combination: each generator term by the largest series of
  // the diagonal it meets (a thread is only worth it for many).
  std::size_t pairs = 0;
  for (int k = 0; k < n - 1 && static_cast<std::size_t>(k) < known(); ++k) {
    const Diagonal& low = diagonals_[static_cast<std::size_t>(n - 1 - k)];
    std::size_t largest = 0;
    for (const auto& e : low.entries) largest = std::max(largest, e.series().size());
    for (const auto& c : low.combinations) largest = std::max(largest, c.value.series().size());
    pairs += largest * generator(static_cast<std::size_t>(k)).series().size();
  }
  std::vector<Series> values(needed.size(), Series(space_.symbols()));
  parallel_for(values.size(), !parallel_worth(pairs, 15, parallel_diagonal_pairs) ? 1 : threads_,
               [&](std::size_t c) { values[c] = combination_value(n, needed[c], input); });
  Diagonal& d = diagonals_.back();
  for (std::size_t c = 0; c < needed.size(); ++c) d.combinations.push_back({needed[c], Gradient(std::move(values[c]), space_)});
}

Series Triangle::combination_value(int n, const Weights& c, const Series& input) const {
  const auto gamma = carried(c);
  Series value = gamma[0].is_zero() ? Series(space_.symbols()) : input * gamma[0];
  std::deque<Gradient> sums;  // combinations of whole diagonals, made for this value only
  std::vector<GradientBracket> terms;
  for (int k = 0; k < n && static_cast<std::size_t>(k) < known(); ++k) {
    const Gradient& W = generator(static_cast<std::size_t>(k));
    if (W.series().is_zero()) continue;
    const int low_n = n - 1 - k;
    Weights w = through_generator(gamma, n, k);
    if (all_zero(w)) continue;
    if (low_n == 0 && first_bracket_) {
      value += first_bracket_(W) * w[0];
      continue;
    }
    const Diagonal& low = diagonals_[static_cast<std::size_t>(low_n)];
    if (!low.whole) {
      terms.push_back({&combination(low_n, w), &W, Rational(1)});
      continue;
    }
    const auto nonzero = std::count_if(w.begin(), w.end(), [](const Rational& x) { return !x.is_zero(); });
    if (nonzero == 1) {  // one entry: its derivatives are already known
      const auto r = static_cast<std::size_t>(std::find_if(w.begin(), w.end(), [](const Rational& x) { return !x.is_zero(); }) - w.begin());
      terms.push_back({&low.entries[r], &W, w[r]});
      continue;
    }
    Series s(space_.symbols());
    for (std::size_t r = 0; r < w.size(); ++r)
      if (!w[r].is_zero()) s += low.entries[r].series() * w[r];
    terms.push_back({&sums.emplace_back(std::move(s), space_), &W, Rational(1)});
  }
  if (!terms.empty()) value += bracket_sum(terms, space_);
  return value;
}

const Gradient& Triangle::combination(int n, const Weights& c) const {
  for (const auto& comb : diagonals_[static_cast<std::size_t>(n)].combinations)
    if (comb.c == c) return comb.value;
  throw std::logic_error("Deprit triangle: a combination of diagonal " + std::to_string(n) + " was not planned");
}

void Triangle::correct(const Series& c, int from_row) {
  Diagonal& d = diagonals_.back();
  if (d.whole) {
    for (std::size_t i = static_cast<std::size_t>(from_row); i < d.entries.size(); ++i)
      d.entries[i] = Gradient(std::move(d.entries[i]).release() + c, space_);
    return;
  }
  for (auto& comb : d.combinations) {
    const Rational g = carried(comb.c)[static_cast<std::size_t>(from_row)];  // Σ_{i≥from_row} c_i
    if (g.is_zero()) continue;
    Series v = std::move(comb.value).release();
    if (g.is_one())
      v += c;
    else
      v += c * g;
    comb.value = Gradient(std::move(v), space_);
  }
}

const Series& Triangle::last() const {
  const Diagonal& d = diagonals_.back();
  if (d.whole) return d.entries.back().series();
  return combination(static_cast<int>(diagonals_.size()) - 1, first_column(static_cast<int>(diagonals_.size()) - 1))
      .series();
}

}  // namespace deprit::detail
