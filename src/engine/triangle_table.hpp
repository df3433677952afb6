// Deprit's triangle as a table built one diagonal at a time, shared by the normal form,
// the Lie transform and the transformation equations (internal to the engine).
#pragma once

#include <deque>
#include <functional>
#include <vector>

#include "deprit/kernel/calculus.hpp"

namespace deprit::detail {

// C(n, k) as an exact coefficient of the recursion. (Not "binomial": the kernel has a
// deprit::detail::binomial of another return type, and the two would collide at link time.)
Rational choose(int n, int k);

// The triangle H^{(i)}_j up to a horizon N, built one diagonal i + j = n at a time. Its
// outputs are the first column T[n][0], n ≤ N.
//
// The recursion is linear, so a diagonal whose entries the later diagonals only need in a
// few linear combinations is computed as those combinations: with γ_i = Σ_{i'≥i} c_{i'},
//     Σ_i c_i T[i][n−i] = γ_0 T[0][n] + Σ_k {Σ_r γ_{r+1} C(n−1−r, k) T[r][n−1−k−r], W_{k+1}},
// one Poisson bracket per generator term instead of one per entry and generator term
// (docs/engine.md). The top diagonal needs one combination (T[N][0]), the next ones a few
// more, each generator term W_{k+1} ≠ 0 adding those of diagonal n + 1 + k. A diagonal that
// needs more than kMaxCombinations is computed whole, and so are all the diagonals below it:
// each combination brackets fresh sums of entries, whose derivatives a whole diagonal does
// not need. Measured: diagonal 17 of order 19 in two combinations 16.2 s, whole 22.1 s; of
// order 20 in three 31.5 s; diagonal 14 of order 18 in five 4.2 s, whole 1.9 s.
//
// The first input may be a canonical coordinate, which is not a Poisson series: then
// `first_bracket` gives {ξ, W} and the entry T[0][0] itself is never used as a series.
class Triangle {
 public:
  // The fewest term pairs of a diagonal's brackets (about 15 ns each on the reference host)
  // that pay for a parallel region on this host (deprit::parallel_min_units).
  static std::size_t parallel_diagonal_pairs();
  static constexpr std::size_t kMaxCombinations = 2;
  using FirstBracket = std::function<Series(const Gradient& W)>;
  // W: the generator terms, which may grow between diagonals (the normal form appends
  // each W_n as it is found; a term not known yet counts as non-zero in the plan).
  // threads: how many entries of a diagonal are computed at once (1 where the caller
  // already runs several triangles side by side).
  Triangle(const PhaseSpace& space, const std::vector<Series>& W, int horizon, FirstBracket first_bracket = {},
           std::size_t threads = 1);
  // A complete generator with its derivatives, shared with other triangles.
  Triangle(const PhaseSpace& space, const std::vector<Gradient>& W, int horizon, FirstBracket first_bracket = {});

  // Appends input H^{(0)}_n and computes diagonal n (n ≤ horizon) with the generator terms
  // known so far.
  void extend(Series input);
  // Adds c to the entries T[i][n−i], i >= from_row, of the last diagonal: a change of an
  // unknown that enters that diagonal at row from_row is carried up it unchanged.
  void correct(const Series& c, int from_row);
  const Series& last() const;  // T[n][0]

 private:
  using Weights = std::vector<Rational>;  // c_i over the rows i = 0 … n of diagonal n
  struct Combination {
    Weights c;
    Gradient value;
  };
  struct Diagonal {
    bool whole = true;
    std::deque<Gradient> entries;           // T[i][n−i] at i, when whole
    std::deque<Combination> combinations;   // otherwise
  };

  std::size_t known() const { return shared_ ? shared_->size() : W_->size(); }
  const Gradient& generator(std::size_t k) const;
  bool may_be_nonzero(std::size_t k) const { return k >= known() || !generator(k).series().is_zero(); }
  // The combinations diagonal n must provide, or none when it must be computed whole.
  std::vector<Weights> plan(int n) const;
  void extend_whole(int n);
  void extend_combinations(int n, const std::vector<Weights>& needed, const Series& input);
  Series brackets(int i, int j) const;  // Σ_k C(j, k) {T[i−1][j−k], W_{k+1}}, whole diagonals
  Series combination_value(int n, const Weights& c, const Series& input) const;
  const Gradient& combination(int n, const Weights& c) const;

  const PhaseSpace& space_;
  const std::vector<Series>* W_ = nullptr;
  const std::vector<Gradient>* shared_ = nullptr;
  int horizon_;
  FirstBracket first_bracket_;
  std::size_t threads_;
  std::deque<Diagonal> diagonals_;  // deques: entries keep their addresses
  mutable std::deque<Gradient> W_gradients_;
};

void check_order(int order);

}  // namespace deprit::detail
