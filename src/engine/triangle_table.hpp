// Deprit's triangle as a table built one diagonal at a time, shared by the normal form,
// the Lie transform and the transformation equations (internal to the engine).
#pragma once

#include <algorithm>
#include <deque>
#include <functional>
#include <stdexcept>
#include <vector>

#include "deprit/kernel/calculus.hpp"
#include "deprit/kernel/parallel.hpp"

namespace deprit::detail {

// C(n, k) as an exact coefficient of the recursion. (Not "binomial": the kernel has a
// deprit::detail::binomial of another return type, and the two would collide at link time.)
inline Rational choose(int n, int k) {
  Rational r(1);
  for (int i = 1; i <= k; ++i) r = r * Rational(n - k + i) / Rational(i);
  return r;
}

// The triangle H^{(i)}_j, built one diagonal i + j = n at a time. The first input may be
// a canonical coordinate, which is not a Poisson series: then `first_bracket` gives
// {ξ, W} and the entry T[0][0] itself is never used as a series.
class Triangle {
 public:
  static constexpr std::size_t kParallelDiagonalPairs = 1u << 16;
  using FirstBracket = std::function<Series(const Gradient& W)>;
  // W: the generator terms, which may grow between diagonals (the normal form appends
  // each W_n as it is found). threads: how many entries of a diagonal are computed at once
  // (1 where the caller already runs several triangles side by side).
  Triangle(const PhaseSpace& space, const std::vector<Series>& W, FirstBracket first_bracket = {},
           std::size_t threads = 1)
      : space_(space), W_(&W), first_bracket_(std::move(first_bracket)), threads_(std::max<std::size_t>(threads, 1)) {}
  // A complete generator with its derivatives, shared with other triangles.
  Triangle(const PhaseSpace& space, const std::vector<Gradient>& W, FirstBracket first_bracket = {})
      : space_(space), shared_(&W), first_bracket_(std::move(first_bracket)), threads_(1) {}

  // Appends input H^{(0)}_n and computes the rest of diagonal n with the generator terms
  // known so far. Entry (i, j) is T[i−1][j+1] plus brackets of entries of earlier
  // diagonals: the brackets of the whole diagonal are independent and run concurrently,
  // then the chain of sums climbs the diagonal.
  void extend(Series input) {
    const int n = static_cast<int>(T_.size());
    T_.emplace_back();
    T_[0].emplace_back(std::move(input), space_);
    for (std::size_t k = 0; k < std::min<std::size_t>(known(), static_cast<std::size_t>(n)); ++k) generator(k);
    // A thread costs tens of microseconds: only diagonals of many term pairs get more.
    std::size_t pairs = 0;
    for (int i = 1; i <= n; ++i)
      for (int k = 0; k <= n - i && static_cast<std::size_t>(k) < known(); ++k)
        pairs += T_[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(n - i - k)].series().size() *
                 generator(static_cast<std::size_t>(k)).series().size();
    std::vector<Series> sums(static_cast<std::size_t>(n), Series(space_.symbols()));  // entry i at i − 1
    parallel_for(sums.size(), pairs < kParallelDiagonalPairs ? 1 : threads_, [&](std::size_t k) {
      const int i = static_cast<int>(k) + 1;
      sums[k] = brackets(i, n - i);
    });
    for (int i = 1; i <= n; ++i) {
      const auto row = static_cast<std::size_t>(i);
      Series e = T_[row - 1][static_cast<std::size_t>(n - i + 1)].series() + sums[row - 1];
      if (i == 1 && first_bracket_ && static_cast<std::size_t>(n - 1) < known())
        e += first_bracket_(generator(static_cast<std::size_t>(n - 1)));  // C(n − 1, n − 1) = 1
      T_[row].emplace_back(std::move(e), space_);
    }
  }
  // Adds c to the entries T[i][n−i] of the last diagonal for i >= from_row: a change of
  // the unknown that enters that diagonal at row from_row is carried up it unchanged.
  void correct(const Series& c, int from_row) {
    const std::size_t n = T_.size() - 1;
    for (std::size_t i = static_cast<std::size_t>(from_row); i <= n; ++i)
      T_[i].back() = Gradient(T_[i].back().series() + c, space_);
  }
  const Series& last() const { return T_.back().back().series(); }        // T[n][0]
  const Series& input(std::size_t n) const { return T_[0][n].series(); }  // T[0][n]

 private:
  // Each entry and each generator term is differentiated once, however many brackets it
  // enters (an entry of row i enters the brackets of every later diagonal).
  std::size_t known() const { return shared_ ? shared_->size() : W_->size(); }
  const Gradient& generator(std::size_t k) const {
    if (shared_) return (*shared_)[k];
    while (W_gradients_.size() <= k) W_gradients_.emplace_back((*W_)[W_gradients_.size()], space_);
    return W_gradients_[k];
  }

  // Σ_k C(j, k) {T[i−1][j−k], W_k} over the generator terms known so far, except the
  // first bracket {ξ, W_j} of a coordinate (added by extend).
  Series brackets(int i, int j) const {
    const auto& prev = T_[static_cast<std::size_t>(i - 1)];
    std::vector<GradientBracket> terms;
    for (int k = 0; k <= j && static_cast<std::size_t>(k) < known(); ++k) {
      if (i == 1 && j - k == 0 && first_bracket_) continue;
      terms.push_back({&prev[static_cast<std::size_t>(j - k)], &generator(static_cast<std::size_t>(k)), choose(j, k)});
    }
    return terms.empty() ? Series(space_.symbols()) : bracket_sum(terms, space_);
  }

  const PhaseSpace& space_;
  const std::vector<Series>* W_ = nullptr;
  const std::vector<Gradient>* shared_ = nullptr;
  FirstBracket first_bracket_;
  std::size_t threads_;
  std::vector<std::deque<Gradient>> T_;  // deques: entries keep their addresses
  mutable std::deque<Gradient> W_gradients_;
};

inline void check_order(int order) {
  if (order < 0) throw std::invalid_argument("the order of a Lie transform must be non-negative");
}

}  // namespace deprit::detail
