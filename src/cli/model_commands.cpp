#include "model_commands.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "arguments.hpp"
#include "deprit/io/json.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/io/output_file.hpp"
#include "deprit/kernel/key.hpp"
#include "deprit/numerics/problem_coordinates.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"
#include "deprit/numerics/theory_layout.hpp"

namespace deprit::cli {

StageProgress stage_progress(const Problem& problem, bool quiet) {
  if (quiet) return {};
  std::vector<std::string> angles;
  for (const auto& stage : problem.plan) angles.push_back(stage.angle);
  return [angles](int stage, int m, std::size_t terms, double s) {
    std::cerr << "deprit: stage " << stage << " (" << angles[static_cast<std::size_t>(stage - 1)] << "), order " << m
              << ": " << terms << " terms, " << std::fixed << std::setprecision(3) << s << " s\n"
              << std::defaultfloat;
  };
}

namespace {

// The osculating state at t = 0 from NAME=VALUE pairs: every angle and momentum once.
template <std::size_t P>
std::array<double, 2 * P> state_of(const std::vector<std::pair<std::string, double>>& given,
                                   const std::array<std::string, 2 * P>& names) {
  std::array<double, 2 * P> x{};
  std::array<bool, 2 * P> seen{};
  auto list = [&] {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ",") + n + "=...";
    return s;
  };
  for (const auto& [name, value] : given) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw std::invalid_argument("--state: '" + shortened(name) + "' is not a coordinate of the model (give " + list() + ")");
    const auto k = static_cast<std::size_t>(it - names.begin());
    x[k] = value;
    seen[k] = true;
  }
  for (std::size_t k = 0; k < 2 * P; ++k)
    if (!seen[k]) throw std::invalid_argument("--state has no value for '" + names[k] + "' (give " + list() + ")");
  return x;
}

template <std::size_t P>
void propagate_pairs(const Problem& problem, const PropagateRequest& r, const ModelPropagateOptions& o, bool quiet) {
  std::vector<std::pair<std::string, double>> params;
  if (!r.params.empty()) params = named_numbers(r.params, "--params");
  // Bad input is reported before the theory is computed: the state as far as it can be
  // checked without the theory (coordinates finite, values real).
  const ProblemCoordinates<double, P> unchecked(problem, params);
  const auto osculating = state_of<P>(named_numbers(r.state, "--state"), unchecked.coordinate_names());
  {
    std::array<double, kMaxSymbols> scratch{};
    unchecked.symbols(osculating, std::span<double>(scratch.data(), unchecked.symbol_count()));
  }
  std::vector<double> times;
  if (!r.times_file.empty()) {
    times = read_times(r.times_file);
  } else {
    if (!o.t_end) throw std::invalid_argument("give --t-end T (with --steps K) or --times FILE");
    for (int k = 0; k <= r.steps; ++k) times.push_back(k * (*o.t_end / r.steps));
  }
  if (!r.out.empty() && std::filesystem::is_directory(r.out))
    throw std::invalid_argument("--out " + r.out + " is a directory; name the CSV file");
  std::optional<AtomicFile> file;  // opened first: an unwritable --out is reported at once
  if (!r.out.empty()) file.emplace(r.out);

  const Theory theory = build_theory(problem, r.order, stage_progress(problem, quiet), true, o.gauge);
  const SeriesDocument doc{theory.symbols, named_series(theory)};
  const TheoryLayout layout = layout_of(problem);
  InterpretedTheory<double, P> evaluator(doc, layout);
  std::vector<const Series*> evaluated;
  for (const auto& [name, s] : theory.transformations) evaluated.push_back(&s);
  for (const auto& [name, s] : theory.frequencies) evaluated.push_back(&s);
  ProblemCoordinates<double, P> coordinates(problem, params, divisor_symbols(evaluated));
  const auto names = coordinates.coordinate_names();
  Propagator<double, InterpretedTheory<double, P>, ProblemCoordinates<double, P>, P> p(
      std::move(evaluator), std::move(coordinates), osculating,
      r.method == "series" ? MeanMethod::series : MeanMethod::newton);
  const TheoryTerms terms = r.terms == "secular" ? TheoryTerms::secular : TheoryTerms::full;
  auto row = [&](double t) {
    const auto x = p.state(t, terms);
    std::string line = number(t);
    for (double v : x) (line += ',') += number(v);
    return line + '\n';
  };
  std::string header = "t";
  for (const auto& n : names) (header += ',') += n;
  header += '\n';
  write_rows(header, times, row, file);
}

template <std::size_t... P>
void dispatch(const Problem& problem, const PropagateRequest& r, const ModelPropagateOptions& o, bool quiet,
              std::index_sequence<P...>) {
  const bool done = ((problem.pairs.size() == P + 1 ? (propagate_pairs<P + 1>(problem, r, o, quiet), true) : false) || ...);
  if (!done)
    throw std::invalid_argument("the model '" + problem.name + "' has " + std::to_string(problem.pairs.size()) +
                                " canonical pairs; deprit propagates at most " + std::to_string(kMaxAngles));
}

}  // namespace

void propagate_model(const PropagateRequest& r, const ModelPropagateOptions& o, bool quiet) {
  const Problem problem = read_model_file(o.model);
  if (r.state.empty()) throw std::invalid_argument("--model needs --state NAME=VALUE,... (the osculating state at t = 0)");
  dispatch(problem, r, o, quiet, std::make_index_sequence<kMaxAngles>{});
}

}  // namespace deprit::cli
