// Evaluators of a theory for the generic Propagator (numerics/propagator.hpp): each
// stage's transformation equations T<s>_{direct,inverse}_<coordinate> and the frequencies
// n_<angle>, found under the names of a TheoryLayout (numerics/theory_layout.hpp), either
// interpreted from the series (any order, e.g. from theory.json) or through a compiled
// module emitted by `deprit generate` (fast: in double through its straight-line code); and
// a compiled module's equations of motion rate_<coordinate> as an integrator's right-hand
// side. P is the number of canonical pairs; the angles handed in are in pair order, and are
// rearranged into the series' own angle order where the two differ.
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/kernel/evaluate.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_layout.hpp"

namespace deprit {

namespace detail {
inline void require_pairs(const TheoryLayout& layout, std::size_t pairs) {
  if (layout.pairs() != pairs || layout.momenta.size() != pairs)
    throw std::invalid_argument("the theory's layout has " + std::to_string(layout.pairs()) + " canonical pairs, not " +
                                std::to_string(pairs));
  if (layout.stages < 1) throw std::invalid_argument("the theory's layout has no transformation stages");
}
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_no_stage(int stage) {
  throw std::out_of_range("the theory has no transformation stage " + std::to_string(stage));
}
[[noreturn, gnu::cold, gnu::noinline]] inline void throw_symbol_count(std::size_t want, std::size_t got) {
  throw std::invalid_argument("the compiled theory takes " + std::to_string(want) + " symbols, not " +
                              std::to_string(got));
}
inline std::size_t stage_index(int stage, bool direct, int stages) {
  if (stage < 1 || stage > stages) [[unlikely]] throw_no_stage(stage);
  return static_cast<std::size_t>((stage - 1) * 2 + (direct ? 0 : 1));
}
// The angles in pair order → the series' angle order: series angle j is pair pair_of[j]'s.
template <std::size_t P>
class AngleOrder {
 public:
  AngleOrder() {
    for (std::size_t k = 0; k < P; ++k) pair_of_[k] = k;
  }
  explicit AngleOrder(const std::vector<std::size_t>& pair_of) {
    for (std::size_t k = 0; k < P; ++k) {
      pair_of_[k] = pair_of[k];
      identity_ = identity_ && pair_of[k] == k;
    }
  }
  template <class T>
  std::array<T, P> operator()(const std::array<T, P>& angles) const {
    if (identity_) return angles;
    return permuted(angles);
  }
  template <class T>
  std::array<T, P> permuted(const std::array<T, P>& angles) const {
    std::array<T, P> a;
    for (std::size_t j = 0; j < P; ++j) a[j] = angles[pair_of_[j]];
    return a;
  }
  // The angles of a canonical state (its first P coordinates) in the series' order, without
  // the test for the identity: the rates' inner loop, where the branch keeps GCC from
  // inlining them (4 % more instructions per evaluation).
  template <class T>
  std::array<T, P> of_state(const std::array<T, 2 * P>& x) const {
    std::array<T, P> a;
    for (std::size_t j = 0; j < P; ++j) a[j] = x[pair_of_[j]];
    return a;
  }

 private:
  std::array<std::size_t, P> pair_of_{};
  bool identity_ = true;
};
}  // namespace detail

// Evaluates the series themselves (deprit::SeriesEvaluator): any order, no compilation.
template <class T, std::size_t P>
class InterpretedTheory {
 public:
  // Throws std::invalid_argument if a transformation equation or frequency is missing
  // (a theory generated with --no-transforms cannot propagate), or if the layout does not
  // fit P or the document's angles.
  InterpretedTheory(const SeriesDocument& theory, const TheoryLayout& layout) : stages_(layout.stages) {
    detail::require_pairs(layout, P);
    TheoryLayout own = layout;
    if (theory.symbols) own.series_angles = theory.symbols->angles();
    order_ = detail::AngleOrder<P>(own.series_angle_pairs());
    deltas_.reserve(static_cast<std::size_t>(2 * stages_));
    for (int stage = 1; stage <= stages_; ++stage)
      for (bool direct : {true, false}) {
        std::vector<std::string> names;
        for (std::size_t i = 0; i < 2 * P; ++i) names.push_back(layout.transformation(stage, direct, i));
        deltas_.push_back(pick(theory, names));
      }
    std::vector<std::string> names;
    for (std::size_t k = 0; k < P; ++k) names.push_back(layout.frequency(k));
    frequencies_.push_back(pick(theory, names));
  }

  int stages() const { return stages_; }
  std::array<T, 2 * P> delta(int stage, bool direct, std::span<const T> symbols, const std::array<T, P>& angles) const {
    const auto a = order_(angles);
    const auto v = deltas_[detail::stage_index(stage, direct, stages_)](symbols, std::span<const T>(a));
    std::array<T, 2 * P> d;
    for (std::size_t i = 0; i < 2 * P; ++i) d[i] = v[i];
    return d;
  }
  std::array<T, P> frequencies(std::span<const T> symbols, const std::array<T, P>& angles) const {
    const auto a = order_(angles);
    const auto v = frequencies_.front()(symbols, std::span<const T>(a));
    std::array<T, P> f;
    for (std::size_t k = 0; k < P; ++k) f[k] = v[k];
    return f;
  }

 private:
  static SeriesEvaluator<T> pick(const SeriesDocument& theory, const std::vector<std::string>& names) {
    std::vector<const Series*> series;
    for (const auto& name : names) {
      const Series* s = theory.find(name);
      if (!s) throw std::invalid_argument("the theory has no series '" + name + "' (generated with --no-transforms?)");
      series.push_back(s);
    }
    return SeriesEvaluator<T>(series);
  }

  int stages_;
  detail::AngleOrder<P> order_;
  std::vector<SeriesEvaluator<T>> deltas_;     // stage 1 direct, stage 1 inverse, stage 2 direct, …
  std::vector<SeriesEvaluator<T>> frequencies_;  // one evaluator of the P frequencies
};

// How CompiledTheory evaluates: in double, by default through the emitted straight-line
// code (one function per transformation, evaluating all its Δ at once); `tables` forces the
// table-driven Horner programs, the path of every other scalar type.
enum class CompiledPath { straight_line, tables };

namespace detail {
// A module emitted with straight-line double code (Module::evaluate_group).
template <class Module>
concept HasStraightLineDouble = requires(std::size_t g, const std::array<double, Module::symbols>& s,
                                         const std::array<double, Module::angles>& a, double* out, const double* c) {
  Module::evaluate_group(g, s, a, out);
  Module::coefficients(g, s, out);
  Module::combine(g, c, a, out);
  { Module::members(g) } -> std::convertible_to<std::span<const std::size_t>>;
  { Module::coefficient_count(g) } -> std::convertible_to<std::size_t>;
  Module::groups;
  Module::max_group_size;
};

// Where the series numbered `wanted` are found among a module's groups: one group holding
// all of them and each one's position in its output, if there is such a group.
template <class Module, std::size_t K>
std::optional<std::pair<std::size_t, std::array<std::size_t, K>>> find_group(const std::array<std::size_t, K>& wanted) {
  if constexpr (HasStraightLineDouble<Module>) {
    for (std::size_t g = 0; g < Module::groups; ++g) {
      const auto members = Module::members(g);
      std::array<std::size_t, K> position{};
      bool all = true;
      for (std::size_t k = 0; k < K && all; ++k) {
        const auto it = std::find(members.begin(), members.end(), wanted[k]);
        all = it != members.end();
        if (all) position[k] = static_cast<std::size_t>(it - members.begin());
      }
      if (all) return std::pair{g, position};
    }
  }
  return std::nullopt;
}

template <class Module>
std::size_t series_index(std::string_view name, const char* what) {
  for (std::size_t i = 0; i < Module::names.size(); ++i)
    if (Module::names[i] == name) return i;
  throw std::invalid_argument(std::string("the compiled ") + what + " has no series '" + std::string(name) + "'");
}

// K series of a module evaluated at one point: through the straight-line group holding them
// (double), or one by one through the tables.
template <class Module, class T, std::size_t K, CompiledPath path>
class CompiledSet {
 public:
  static constexpr bool straight_line_available =
      std::is_same_v<T, double> && path == CompiledPath::straight_line && HasStraightLineDouble<Module>;

  CompiledSet() = default;
  explicit CompiledSet(const std::array<std::size_t, K>& series) : series_(series) {
    if constexpr (straight_line_available) group_ = find_group<Module, K>(series);
  }
  bool straight_line() const { return group_.has_value(); }

  // The K series at fixed symbols as functions of the angles alone: the coefficients of
  // their trigonometric arguments computed once (straight-line double code).
  class AtFixedSymbols {
   public:
    std::array<T, K> operator()(const std::array<T, Module::angles>& angles) const {
      std::array<T, K> v{};
      if constexpr (straight_line_available) {
        std::array<double, std::max<std::size_t>(1, Module::max_group_size)> out;
        Module::combine(group_, coefficients_.data(), angles, out.data());
        for (std::size_t k = 0; k < K; ++k) v[k] = out[position_[k]];
      }
      return v;
    }

   private:
    friend class CompiledSet;
    std::size_t group_ = 0;
    std::array<std::size_t, K> position_{};
    std::vector<double> coefficients_;
  };
  // Nothing without straight-line code.
  std::optional<AtFixedSymbols> at_fixed_symbols(const std::array<T, Module::symbols>& symbols) const {
    if constexpr (straight_line_available) {
      if (group_) {
        AtFixedSymbols f;
        f.group_ = group_->first;
        f.position_ = group_->second;
        f.coefficients_.resize(Module::coefficient_count(f.group_));
        Module::coefficients(f.group_, symbols, f.coefficients_.data());
        return f;
      }
    } else {
      static_cast<void>(symbols);
    }
    return std::nullopt;
  }

  std::array<T, K> operator()(const std::array<T, Module::symbols>& symbols, const std::array<T, Module::angles>& angles) const {
    std::array<T, K> v;
    if constexpr (straight_line_available) {
      if (group_) {
        std::array<double, std::max<std::size_t>(1, Module::max_group_size)> out;
        Module::evaluate_group(group_->first, symbols, angles, out.data());
        for (std::size_t k = 0; k < K; ++k) v[k] = out[group_->second[k]];
        return v;
      }
    }
    const typename Module::template workspace<T> w(symbols, angles);
    for (std::size_t k = 0; k < K; ++k) v[k] = Module::evaluate(series_[k], w);
    return v;
  }

 private:
  std::array<std::size_t, K> series_{};
  std::optional<std::pair<std::size_t, std::array<std::size_t, K>>> group_;
};
}  // namespace detail

// Evaluates a compiled module; Module is the `Module` type of an emitted theory.hpp.
template <class Module, class T, std::size_t P, CompiledPath path = CompiledPath::straight_line>
class CompiledTheory {
  static_assert(Module::angles == P, "the module's angles are not the P angles of the canonical pairs");
  template <std::size_t K>
  using Set = detail::CompiledSet<Module, T, K, path>;

 public:
  // Throws std::invalid_argument if the module lacks one of the layout's series.
  explicit CompiledTheory(const TheoryLayout& layout) : stages_(layout.stages) {
    detail::require_pairs(layout, P);
    order_ = detail::AngleOrder<P>(layout.series_angle_pairs());
    deltas_.reserve(static_cast<std::size_t>(2 * stages_));
    for (int stage = 1; stage <= stages_; ++stage)
      for (bool direct : {true, false}) {
        std::array<std::size_t, 2 * P> series;
        for (std::size_t i = 0; i < 2 * P; ++i)
          series[i] = detail::series_index<Module>(layout.transformation(stage, direct, i), "theory");
        deltas_.push_back(Set<2 * P>(series));
      }
    std::array<std::size_t, P> f;
    for (std::size_t k = 0; k < P; ++k) f[k] = detail::series_index<Module>(layout.frequency(k), "theory");
    frequencies_ = Set<P>(f);
  }

  static constexpr std::size_t symbol_count = Module::symbols;
  using Symbols = std::array<T, Module::symbols>;

  int stages() const { return stages_; }
  std::array<T, 2 * P> delta(int stage, bool direct, const Symbols& symbols, const std::array<T, P>& angles) const {
    return deltas_[detail::stage_index(stage, direct, stages_)](symbols, order_(angles));
  }
  std::array<T, 2 * P> delta(int stage, bool direct, std::span<const T> symbols, const std::array<T, P>& angles) const {
    return delta(stage, direct, module_symbols(symbols), angles);
  }
  std::array<T, P> frequencies(const Symbols& symbols, const std::array<T, P>& angles) const {
    return frequencies_(symbols, order_(angles));
  }
  std::array<T, P> frequencies(std::span<const T> symbols, const std::array<T, P>& angles) const {
    return frequencies(module_symbols(symbols), angles);
  }

  // Δ of one transformation at fixed symbols as a function of the angles (in pair order)
  // alone, with the coefficients of its arguments computed once.
  class FixedDelta {
   public:
    std::array<T, 2 * P> operator()(const std::array<T, P>& angles) const { return at_(order_(angles)); }

   private:
    friend class CompiledTheory;
    typename Set<2 * P>::AtFixedSymbols at_;
    detail::AngleOrder<P> order_;
  };
  // Nothing without straight-line code. The propagator uses it for the last stage's direct
  // transformation along a trajectory, where the symbols — the mean momenta and the
  // parameters — do not change.
  std::optional<FixedDelta> fixed_delta(int stage, bool direct, std::span<const T> symbols) const {
    const auto& set = deltas_[detail::stage_index(stage, direct, stages_)];
    if (!set.straight_line()) return std::nullopt;
    auto at = set.at_fixed_symbols(module_symbols(symbols));
    if (!at) return std::nullopt;
    FixedDelta f;
    f.at_ = std::move(*at);
    f.order_ = order_;
    return f;
  }
  // Whether every transformation and the frequencies go through straight-line code.
  bool straight_line() const {
    return frequencies_.straight_line() &&
           std::all_of(deltas_.begin(), deltas_.end(), [](const auto& d) { return d.straight_line(); });
  }

 private:
  static std::array<T, Module::symbols> module_symbols(std::span<const T> symbols) {
    if (symbols.size() != Module::symbols) [[unlikely]] detail::throw_symbol_count(Module::symbols, symbols.size());
    std::array<T, Module::symbols> s;
    std::copy(symbols.begin(), symbols.end(), s.begin());
    return s;
  }

  int stages_;
  detail::AngleOrder<P> order_;
  std::vector<Set<2 * P>> deltas_;        // stage 1 direct, stage 1 inverse, stage 2 direct, …
  Set<P> frequencies_;
};

// The equations of motion rate_<coordinate> of a compiled module as an integrator's
// right-hand side x ↦ dx/dt on canonical states, the symbols from a Coordinates object
// (numerics/propagator.hpp) — at fixed parameters — and straight-line code when the module
// has it.
template <class Module, std::size_t P, class Coordinates, CompiledPath path = CompiledPath::straight_line>
  requires PropagationCoordinates<Coordinates, double, P>
class CompiledRates {
  static_assert(Module::angles == P, "the module's angles are not the P angles of the canonical pairs");

 public:
  // std::invalid_argument if the module lacks a rate or the coordinates' symbols are not
  // the module's.
  CompiledRates(const TheoryLayout& layout, Coordinates coordinates) : coordinates_(std::move(coordinates)) {
    if (layout.pairs() != P || layout.momenta.size() != P)
      throw std::invalid_argument("the theory's layout has " + std::to_string(layout.pairs()) +
                                  " canonical pairs, not " + std::to_string(P));
    if (coordinates_.symbol_count() != Module::symbols)
      throw std::invalid_argument("the coordinates give " + std::to_string(coordinates_.symbol_count()) +
                                  " symbols, the module takes " + std::to_string(Module::symbols));
    order_ = detail::AngleOrder<P>(layout.series_angle_pairs());
    std::array<std::size_t, 2 * P> series;
    for (std::size_t i = 0; i < 2 * P; ++i) series[i] = detail::series_index<Module>(layout.rate(i), "module");
    rates_ = detail::CompiledSet<Module, double, 2 * P, path>(series);
  }
  // x inside the problem's domain, as an integrator checks first: the symbols come from the
  // coordinates' symbols_in_domain where they have it (no second check).
  std::array<double, 2 * P> operator()(const CanonicalState<double, P>& x) const {
    std::array<double, Module::symbols> s;
    if constexpr (HasSymbolsInDomain<Coordinates, double, P>) coordinates_.symbols_in_domain(x, std::span<double>(s));
    else coordinates_.symbols(x, std::span<double>(s));
    return rates_(s, order_.of_state(x));
  }
  bool straight_line() const { return rates_.straight_line(); }
  const Coordinates& coordinates() const { return coordinates_; }

 private:
  Coordinates coordinates_;
  detail::AngleOrder<P> order_;
  detail::CompiledSet<Module, double, 2 * P, path> rates_;
};

}  // namespace deprit
