// A perturbation problem for Deprit's method, described as data: the symbols, the canonical
// and circle pairs, the state functions' derivative rules, the ordered Hamiltonian and the
// averaging plan. build_theory() turns any such problem into its theory — every stage's
// normal form and generator, the frequencies, the transformation equations and the
// equations of motion — under names taken from the problem (docs/models.md).
//
// The conventions are the paper's: H = Σ εᵐ/m! H_m (a term H_2 includes the 2!), the
// bracket {f, g} = Σ ∂f/∂q ∂g/∂p − ∂f/∂p ∂g/∂q, transformation equations as differences Δ.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "deprit/engine/averaging.hpp"
#include "deprit/engine/transformation.hpp"
#include "deprit/io/formula.hpp"
#include "deprit/io/latex.hpp"
#include "deprit/kernel/calculus.hpp"

namespace deprit {

// ∂symbol/∂momentum for the momenta it depends on, e.g. (3.3).
struct StateFunctionRule {
  std::string symbol;
  std::vector<std::pair<std::string, Series>> derivatives;  // (momentum, ∂symbol/∂momentum)
};

// The choice φ_m of one stage's generator terms (engine/homological.hpp). Empty: zero mean,
// φ_m = 0. Otherwise φ_m = even_harmonics_at_zero(W_m, angle) = ½[W_m(θ = 0) + W_m(θ = π)]
// for each listed m (the index of W<s>_m), and 0 for the others.
struct StageGauge {
  std::vector<int> even_harmonics_at_zero;
  bool is_zero_mean() const noexcept { return even_harmonics_at_zero.empty(); }
  friend bool operator==(const StageGauge&, const StageGauge&) = default;
};

// One averaging stage: the angle it eliminates, and the generator gauge of each named
// gauge choice; a choice the stage does not list is zero mean there.
struct StagePlan {
  std::string angle;
  std::vector<std::pair<std::string, StageGauge>> gauges;
  // The rule under the named choice (zero mean when not listed).
  StageGauge gauge(const std::string& name) const;
};

// The zero-mean choice, always available: φ_m = 0 in every stage.
inline constexpr const char* kZeroMeanGauge = "zero-mean";

// How the LaTeX document names the problem's symbols (model/problem_document.hpp; the
// attitude model's [latex] table gives attitude::latex_notation). A symbol or angle not in `names` gets
// default_latex_name(); a circle pair (c, s) not in `circle_angles` the name of its angle
// from c's name (cI → I). Momenta, angles and circle angles get one prime per stage of
// transformed variables, at most max_primes[name] (M and J change only in the attitude
// model's first stage, N in neither); parameters none.
struct ProblemNotation {
  std::map<std::string, std::string> names;
  std::map<std::string, std::string> circle_angles;  // cos symbol of a circle pair → angle
  std::map<std::string, int> max_primes;
  std::vector<std::string> factor_order;  // empty: parameters, then momenta, in symbol order
};

// "theta" → "\theta", "a1" → "a_1", "omega_0" → "\omega_0", "omega12" → "\omega_{12}", "ell" → "\ell",
// "x" → "x", "Jz" → "\mathrm{Jz}".
std::string default_latex_name(const std::string& name);

// A coordinate of Newton's chart (numerics/problem_coordinates.hpp): while the mean state
// is solved for, it stands in for a momentum whose difference steps could leave the domain,
// e.g. the inclination J = acos(N/M) for N near |N| = M.
struct ChartCoordinate {
  std::string momentum;  // the momentum it replaces
  std::string name;      // e.g. "J"
  Formula value;         // the coordinate at a state, in the symbols (Problem::chart_names)
  Formula inverse;       // the momentum, in the other momenta, the parameters and the chart's names
};

struct Problem {
  std::string name;                 // e.g. "duffing"
  std::string description;
  SymbolSetPtr symbols;
  std::vector<std::string> momenta;          // in symbol order
  std::vector<std::string> parameters;       // in symbol order
  std::vector<std::string> state_functions;  // in symbol order
  std::vector<std::pair<std::string, std::string>> pairs;  // canonical pairs (angle, momentum)
  std::vector<StateFunctionRule> state_function_rules;
  // The value of each state function (in the order of state_functions) as a formula in the
  // symbols, e.g. cI = L/M, sI = sqrt(1 - cI^2): the engine needs only the derivatives,
  // propagation the values. Empty when the model gives none.
  std::vector<Formula> state_values;
  std::vector<ChartCoordinate> chart;  // empty: Newton solves for the state's own coordinates
  std::vector<Series> hamiltonian;  // H_0, H_1, … with H = Σ εᵐ/m! H_m
  // True when every H_m beyond the listed ones is zero; false when they are unknown (a
  // truncated expansion), and then a theory of an order above the last listed H_m is refused.
  bool complete = true;
  std::vector<StagePlan> plan;
  std::vector<std::string> gauges;  // the named gauge choices, kZeroMeanGauge first
  ProblemNotation notation;
  // The model file's text when the problem was read from one (io/model_file.hpp): a theory
  // records it as its "model" property, so that the file it came from travels with it.
  std::string text;

  // The names the chart's formulas are written in: the symbols, in symbol order, then the
  // chart's coordinates.
  std::vector<std::string> chart_names() const;

  // The phase space: the canonical pairs and the state functions' rules.
  PhaseSpace phase_space() const;
  // The notation of the variables after `stage` transformations (0: the original ones).
  LatexNotation latex_notation(int stage) const;
};

// Checks the problem's consistency (std::invalid_argument naming what is wrong): the
// roles partition the symbols, every momentum has its angle, the rules name state functions
// and momenta, the Hamiltonian and plan are non-empty, the plan's angles are known and
// distinct, the gauges are known. (The checks that need the series — a derivative that
// contradicts a circle pair — are PhaseSpace's.)
void validate(const Problem& problem);

// The highest order build_theory accepts (exponents and multipliers stay in the packed
// range; the cost grows steeply with the order).
inline constexpr int kMaxProblemOrder = 30;

struct Theory {
  int order = 0;
  std::string gauge;
  SymbolSetPtr symbols;
  std::vector<Series> H;              // H_0 …: all of them when complete, else H_0 … H_N
  std::vector<AveragingStage> stages; // stage s at index s − 1: K<s>_m, W<s>_m
  // n_<angle> = ∂K/∂p of K = Σ_{m≤N} K_m/m! of the last stage, one per canonical pair,
  // in the order of the momenta in the symbol list.
  std::vector<std::pair<std::string, Series>> frequencies;
  // T<s>_direct_<coordinate> then T<s>_inverse_<coordinate> for each stage s, the
  // coordinates the angles then the momenta in pair order; Δ = Σ_n ξ^{(n)}/n! to the length
  // of the stage's generator. Empty when not requested.
  std::vector<std::pair<std::string, Series>> transformations;
  // rate_<angle> = ∂H/∂p then rate_<momentum> = −∂H/∂q in pair order, of H = Σ H_m/m!
  // (the listed terms when complete, else m ≤ N).
  std::vector<std::pair<std::string, Series>> equations_of_motion;
};

// Per order of each stage: (stage 1, 2, …, order, terms, seconds).
using StageProgress = std::function<void(int stage, int order, std::size_t terms, double seconds)>;

// The theory of order N under the named gauge choice. std::invalid_argument, naming the
// stage and its angle, for what the engine cannot do: an order outside [1, kMaxProblemOrder]
// or beyond the known terms of an incomplete Hamiltonian, an unknown gauge, a stage whose
// angle an earlier stage eliminated, an angle that no term of the Hamiltonian up to order N
// rotates, a driving frequency that is not a monomial (small divisors of several
// frequencies, which quadrature cannot solve), or a leading term that neither drives nor is
// inert (engine/averaging.hpp).
//
// `between_orders` is called after each order of every transformation triangle, from the
// threads that run them (engine/transformation.hpp): it may throw to interrupt, and the
// exception reaches the caller once the triangles running at that moment have stopped.
Theory build_theory(const Problem& problem, int order, const StageProgress& progress = {},
                    bool transformations = false, const std::string& gauge = kZeroMeanGauge,
                    const BetweenOrders& between_orders = {});

// The theory's series under their interchange names: H_m, then K<s>_m and W<s>_m stage by
// stage, n_<angle>, rate_<coordinate>, then the transformations (for the attitude problem
// exactly attitude::named_series).
std::vector<std::pair<std::string, Series>> named_series(const Theory& theory);

}  // namespace deprit
