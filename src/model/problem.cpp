#include "deprit/model/problem.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "deprit/engine/transformation.hpp"
#include "deprit/io/text.hpp"
#include "deprit/kernel/parallel.hpp"

namespace deprit {

StageGauge StagePlan::gauge(const std::string& name) const {
  for (const auto& [n, g] : gauges)
    if (n == name) return g;
  return {};
}

namespace {

bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

const char* const kGreek[] = {"alpha", "beta",  "gamma",   "delta", "epsilon", "varepsilon", "zeta",  "eta",
                              "theta", "vartheta", "iota", "kappa", "lambda",  "mu",         "nu",    "xi",
                              "pi",    "rho",   "sigma",   "tau",   "upsilon", "phi",        "varphi", "chi",
                              "psi",   "omega", "Gamma",   "Delta", "Theta",   "Lambda",     "Xi",    "Pi",
                              "Sigma", "Upsilon", "Phi",   "Psi",   "Omega",   "ell"};

std::string latex_base(const std::string& base) {
  for (const char* g : kGreek)
    if (base == g) return std::string("\\") + g;
  if (base.size() == 1) return base;
  return "\\mathrm{" + base + "}";
}

std::string subscript(const std::string& tex) { return tex.size() == 1 ? "_" + tex : "_{" + tex + "}"; }

std::string primes(int n) { return std::string(static_cast<std::size_t>(std::max(n, 0)), '\''); }

// The circle angle's name from the cosine's: cI → I, cos_i → i; otherwise the cosine's name.
std::string circle_angle_name(const std::string& c) {
  if (c.rfind("cos_", 0) == 0 && c.size() > 4) return c.substr(4);
  if (c.rfind("cos", 0) == 0 && c.size() > 3) return c.substr(3);
  if (c.size() > 1 && c[0] == 'c') return c.substr(1);
  return c;
}

Rational factorial(int n) {
  Rational r(1);
  for (int i = 2; i <= n; ++i) r *= Rational(i);
  return r;
}

GaugeRule rule_of(const StageGauge& gauge, std::size_t angle) {
  if (gauge.is_zero_mean()) return {};
  return [orders = gauge.even_harmonics_at_zero, angle](int m, const Series& W) {
    return std::find(orders.begin(), orders.end(), m) != orders.end() ? even_harmonics_at_zero(W, angle)
                                                                        : Series(W.symbols());
  };
}

bool is_monomial_free_of_angles(const Series& f) {
  if (f.size() != 1) return false;
  const TermSpec t = f.unpack(f.terms()[0]);
  if (t.is_sin) return false;
  return std::all_of(t.multipliers.begin(), t.multipliers.end(), [](int m) { return m == 0; });
}

// Δ = Σ_n ξ^{(n)}/n! of every canonical coordinate, both directions, one stage. The
// triangles share only the immutable generator, so they run on all cores; the results are
// stored in a fixed order, so the output does not depend on the scheduling.
void add_transformations(int stage, const std::vector<Series>& W, const PhaseSpace& space,
                         const BetweenOrders& between_orders, std::vector<std::pair<std::string, Series>>& out) {
  const SymbolSetPtr& symbols = space.symbols();
  const std::size_t coordinates = 2 * space.pairs().size(), jobs = 2 * coordinates;
  const int order = static_cast<int>(W.size());
  std::vector<Series> deltas(jobs, Series(symbols));
  const std::vector<Gradient> generator = generator_gradients(W, space);
  parallel_for(jobs, hardware_threads(), [&](std::size_t job) {
    const bool direct = job < coordinates;
    const std::size_t c = job % coordinates, n = space.pairs().size();
    const CanonicalCoordinate xi{c < n ? CanonicalCoordinate::angle : CanonicalCoordinate::momentum, c % n};
    deltas[job] = transformation_delta(xi, generator, space, order, direct, between_orders);
  });
  for (std::size_t job = 0; job < jobs; ++job) {
    const std::size_t c = job % coordinates, n = space.pairs().size();
    const CanonicalPair& pair = space.pairs()[c % n];
    std::string name = "T";  // appended piecewise: GCC 12 misreports -Wrestrict on a + chain
    name += std::to_string(stage);
    name += job < coordinates ? "_direct_" : "_inverse_";
    name += c < n ? symbols->angles()[pair.angle] : symbols->symbols()[pair.momentum];
    out.emplace_back(std::move(name), std::move(deltas[job]));
  }
}

}  // namespace

std::string default_latex_name(const std::string& name) {
  const auto underscore = name.find('_');
  if (underscore != std::string::npos && underscore > 0 && underscore + 1 < name.size())
    return latex_base(name.substr(0, underscore)) + subscript(default_latex_name(name.substr(underscore + 1)));
  std::size_t digits = name.size();
  while (digits > 0 && name[digits - 1] >= '0' && name[digits - 1] <= '9') --digits;
  if (digits == 0) return name;
  if (digits < name.size()) return latex_base(name.substr(0, digits)) + subscript(name.substr(digits));
  return latex_base(name);
}

std::vector<std::string> Problem::chart_names() const {
  std::vector<std::string> names = symbols->symbols();
  for (const ChartCoordinate& c : chart) names.push_back(c.name);
  return names;
}

PhaseSpace Problem::phase_space() const {
  PhaseSpace space(symbols, pairs);
  for (const auto& rule : state_function_rules) space.declare_state_function(rule.symbol, rule.derivatives);
  return space;
}

LatexNotation Problem::latex_notation(int stage) const {
  auto primed = [&](const std::string& key) {
    auto it = notation.max_primes.find(key);
    return primes(it == notation.max_primes.end() ? stage : std::min(stage, it->second));
  };
  auto base = [&](const std::string& n) {
    auto it = notation.names.find(n);
    return it == notation.names.end() ? default_latex_name(n) : it->second;
  };
  LatexNotation out;
  for (std::size_t i = 0; i < symbols->symbol_count(); ++i) {
    const std::string& s = symbols->symbols()[i];
    const auto circle = symbols->circle_of(i);
    const bool parameter = contains(parameters, s);
    if (circle) {
      if (circle->cos_index != i) continue;
      auto it = notation.circle_angles.find(s);
      const std::string angle = it == notation.circle_angles.end() ? default_latex_name(circle_angle_name(s)) : it->second;
      out.circle_angles[s] = angle + (parameter ? "" : primed(s));
      continue;
    }
    out.names[s] = base(s) + (parameter ? "" : primed(s));
  }
  for (const std::string& a : symbols->angles()) out.names[a] = base(a) + primed(a);
  out.factor_order = notation.factor_order;
  if (out.factor_order.empty()) {
    for (const auto& p : parameters)
      if (!symbols->circle_of(symbols->symbol_index(p))) out.factor_order.push_back(p);
    out.factor_order.insert(out.factor_order.end(), momenta.begin(), momenta.end());
  }
  return out;
}

void validate(const Problem& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("problem: " + what); };
  if (!p.symbols) fail("no symbol set");
  const SymbolSet& s = *p.symbols;
  std::set<std::string> seen;
  for (const auto* role : {&p.momenta, &p.parameters, &p.state_functions})
    for (const auto& x : *role) {
      if (!s.find_symbol(x)) fail("'" + x + "' is not a symbol of the symbol set");
      if (!seen.insert(x).second) fail("'" + x + "' has two roles");
    }
  for (const auto& x : s.symbols())
    if (!seen.count(x)) fail("the symbol '" + x + "' is neither a momentum, a parameter nor a state function");
  for (const auto& c : s.circle_pairs()) {
    const std::string &cs = s.symbols()[c.cos_index], &sn = s.symbols()[c.sin_index];
    if (contains(p.momenta, cs) || contains(p.momenta, sn))
      fail("the circle pair (" + cs + ", " + sn + ") holds a momentum");
    if (contains(p.parameters, cs) != contains(p.parameters, sn))
      fail("the circle pair (" + cs + ", " + sn + ") mixes a parameter and a state function");
  }
  std::set<std::string> paired_angles, paired_momenta;
  for (const auto& [q, m] : p.pairs) {
    if (!s.find_angle(q)) fail("the pair (" + q + ", " + m + ") names an unknown angle");
    if (!contains(p.momenta, m)) fail("the pair (" + q + ", " + m + ") names '" + m + "', which is not a momentum");
    if (!paired_angles.insert(q).second) fail("the angle '" + q + "' is in two pairs");
    if (!paired_momenta.insert(m).second) fail("the momentum '" + m + "' is in two pairs");
  }
  for (const auto& m : p.momenta)
    if (!paired_momenta.count(m)) fail("the momentum '" + m + "' has no conjugate angle");
  for (const auto& a : s.angles())
    if (!paired_angles.count(a)) fail("the angle '" + a + "' has no conjugate momentum");
  std::set<std::string> ruled;
  for (const auto& r : p.state_function_rules) {
    if (!contains(p.state_functions, r.symbol)) fail("a derivative rule for '" + r.symbol + "', which is not a state function");
    if (!ruled.insert(r.symbol).second) fail("two derivative rules for '" + r.symbol + "'");
    for (const auto& [m, d] : r.derivatives) {
      if (!contains(p.momenta, m)) fail("the rule for '" + r.symbol + "' differentiates by '" + m + "', not a momentum");
      if (!(*d.symbols() == s)) fail("the rule for '" + r.symbol + "' is on another symbol set");
    }
  }
  for (const auto& f : p.state_functions)
    if (!ruled.count(f)) fail("the state function '" + f + "' has no derivative rule");
  if (p.hamiltonian.empty()) fail("the Hamiltonian has no terms");
  for (const auto& h : p.hamiltonian)
    if (!(*h.symbols() == s)) fail("a term of the Hamiltonian is on another symbol set");
  if (p.plan.empty()) fail("the averaging plan names no stage");
  if (p.gauges.empty() || p.gauges[0] != kZeroMeanGauge) fail("the gauge choices must begin with zero-mean");
  std::vector<std::string> averaged;
  for (std::size_t k = 0; k < p.plan.size(); ++k) {
    const StagePlan& st = p.plan[k];
    const std::string stage = "stage " + std::to_string(k + 1);
    if (!s.find_angle(st.angle)) fail(stage + " averages '" + st.angle + "', which is not an angle");
    const auto earlier = std::find(averaged.begin(), averaged.end(), st.angle);
    if (earlier != averaged.end())
      fail(stage + " averages '" + st.angle + "', which stage " + std::to_string(earlier - averaged.begin() + 1) +
           " already eliminated");
    averaged.push_back(st.angle);
    for (const auto& [name, g] : st.gauges) {
      if (!contains(p.gauges, name)) fail(stage + " names the gauge '" + name + "', which is not declared");
      for (int m : g.even_harmonics_at_zero)
        if (m < 1) fail(stage + ", gauge '" + name + "': generator indices start at 1");
    }
  }
}

Theory build_theory(const Problem& problem, int order, const StageProgress& progress, bool transformations,
                    const std::string& gauge, const BetweenOrders& between_orders) {
  validate(problem);
  if (order < 1 || order > kMaxProblemOrder)
    throw std::invalid_argument("the order of the theory must be between 1 and " + std::to_string(kMaxProblemOrder) +
                                ", got " + std::to_string(order));
  const int known = static_cast<int>(problem.hamiltonian.size()) - 1;
  if (!problem.complete && order > known)
    throw std::invalid_argument("the Hamiltonian of '" + problem.name + "' is known only to order " +
                                std::to_string(known) + " (H_0 … H_" + std::to_string(known) +
                                ", not complete): a theory of order " + std::to_string(order) + " needs H_0 … H_" +
                                std::to_string(order));
  if (!contains(problem.gauges, gauge)) {
    std::string known_gauges;
    for (const auto& g : problem.gauges) known_gauges += (known_gauges.empty() ? "" : ", ") + g;
    throw std::invalid_argument("unknown gauge '" + gauge + "' (the problem offers " + known_gauges + ")");
  }
  const SymbolSetPtr& symbols = problem.symbols;
  const PhaseSpace space = problem.phase_space();

  Theory theory;
  theory.order = order;
  theory.gauge = gauge;
  theory.symbols = symbols;
  theory.H = problem.hamiltonian;
  if (!problem.complete) theory.H.resize(static_cast<std::size_t>(order) + 1, Series(symbols));

  std::vector<Series> current = theory.H;
  for (std::size_t k = 0; k < problem.plan.size(); ++k) {
    const StagePlan& plan = problem.plan[k];
    const int stage = static_cast<int>(k) + 1;
    const std::size_t angle = symbols->angle_index(plan.angle);
    const std::string where = "stage " + std::to_string(stage) + " (averaging '" + plan.angle + "')";
    std::size_t p = 0;
    for (const auto& pair : space.pairs())
      if (pair.angle == angle) p = pair.momentum;
    // The driving term is the first H_r with a frequency along the angle; L₀ = ω ∂/∂θ is
    // solved by quadrature only when ω is a monomial (engine/homological.hpp). A sum of
    // frequencies would leave small divisors that vanish on resonances.
    std::optional<std::size_t> r;
    Series omega(symbols);
    for (std::size_t m = 0; m < current.size() && m <= static_cast<std::size_t>(order) && !r; ++m) {
      omega = -partial_momentum(current[m], p, space);
      if (!omega.is_zero()) r = m;
    }
    if (!r)
      throw std::invalid_argument(where + ": no term of the Hamiltonian up to order " + std::to_string(order) +
                                  " rotates '" + plan.angle + "' (∂H_m/∂" + symbols->symbols()[p] +
                                  " = 0), so there is no frequency to average it with");
    if (!is_monomial_free_of_angles(omega))
      throw std::invalid_argument(where + ": the driving frequency ω = −∂H_" + std::to_string(*r) + "/∂" +
                                  symbols->symbols()[p] + " = " + to_text(omega) +
                                  " is not a monomial free of the angles; the homological equation would have small "
                                  "divisors of several terms, which quadrature cannot solve");
    Progress report;
    if (progress) report = [&progress, stage](int m, std::size_t terms, double s) { progress(stage, m, terms, s); };
    try {
      theory.stages.push_back(average_angle(current, angle, space, order, rule_of(plan.gauge(gauge), angle), report));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    } catch (const std::logic_error& e) {
      throw std::logic_error(where + ": " + e.what());
    }
    current = theory.stages.back().K;
  }

  Series K(symbols);
  for (std::size_t m = 0; m < current.size(); ++m) K += current[m] / factorial(static_cast<int>(m));
  for (std::size_t i = 0; i < symbols->symbol_count(); ++i)
    for (const auto& pair : space.pairs())
      if (pair.momentum == i)
        theory.frequencies.emplace_back("n_" + symbols->angles()[pair.angle], partial_momentum(K, i, space));

  if (transformations)
    for (std::size_t k = 0; k < theory.stages.size(); ++k)
      add_transformations(static_cast<int>(k) + 1, theory.stages[k].W, space, between_orders, theory.transformations);

  Series H(symbols);
  for (std::size_t m = 0; m < theory.H.size(); ++m) H += theory.H[m] / factorial(static_cast<int>(m));
  for (const auto& [q, p] : space.pairs())
    theory.equations_of_motion.emplace_back("rate_" + symbols->angles()[q], partial_momentum(H, p, space));
  for (const auto& [q, p] : space.pairs())
    theory.equations_of_motion.emplace_back("rate_" + symbols->symbols()[p], -partial_angle(H, q));
  return theory;
}

std::vector<std::pair<std::string, Series>> named_series(const Theory& t) {
  std::vector<std::pair<std::string, Series>> out;
  auto add_all = [&](const std::string& prefix, const std::vector<Series>& v, std::size_t first_index) {
    for (std::size_t m = 0; m < v.size(); ++m) out.emplace_back(prefix + std::to_string(m + first_index), v[m]);
  };
  add_all("H_", t.H, 0);
  for (std::size_t k = 0; k < t.stages.size(); ++k) {
    const std::string s = std::to_string(k + 1);
    add_all("K" + s + "_", t.stages[k].K, 0);
    add_all("W" + s + "_", t.stages[k].W, 1);
  }
  out.insert(out.end(), t.frequencies.begin(), t.frequencies.end());
  out.insert(out.end(), t.equations_of_motion.begin(), t.equations_of_motion.end());
  out.insert(out.end(), t.transformations.begin(), t.transformations.end());
  return out;
}

}  // namespace deprit
