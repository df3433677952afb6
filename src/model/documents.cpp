#include "deprit/model/documents.hpp"

#include <algorithm>
#include <stdexcept>

#include "deprit/io/latex.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/theory_document.hpp"

namespace deprit {

namespace {

bool same_rules(const std::vector<StateFunctionRule>& a, const std::vector<StateFunctionRule>& b) {
  if (a.size() != b.size()) return false;
  for (const auto& rule : a) {
    const auto other = std::find_if(b.begin(), b.end(), [&](const auto& r) { return r.symbol == rule.symbol; });
    if (other == b.end() || other->derivatives.size() != rule.derivatives.size()) return false;
    for (const auto& derivative : rule.derivatives) {
      const auto e = std::find_if(other->derivatives.begin(), other->derivatives.end(),
                                  [&](const auto& x) { return x.first == derivative.first; });
      if (e == other->derivatives.end() || !(e->second == derivative.second)) return false;
    }
  }
  return true;
}

bool same_plan(const std::vector<StagePlan>& a, const std::vector<StagePlan>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t s = 0; s < a.size(); ++s)
    if (a[s].angle != b[s].angle || a[s].gauges != b[s].gauges) return false;
  return true;
}

// The paper's problem, or another; nullopt: the theory names no model.
struct Choice {
  std::optional<Problem> model;
  bool papers = false;
};

Choice choose(const SeriesDocument& doc, std::string_view source) {
  Choice c;
  c.model = theory_model(doc, source);
  const bool attitude_symbols = doc.symbols && *doc.symbols == *attitude::symbol_set();
  if (!c.model) {
    if (!attitude_symbols)
      throw std::invalid_argument(std::string(source) +
                                  " has no \"model\" property: regenerate it with deprit generate --model FILE");
    c.papers = true;
    return c;
  }
  c.papers = is_papers_problem(*c.model);
  if (c.papers && !attitude_symbols)
    throw std::invalid_argument("the series of " + std::string(source) +
                                " are not over the symbols and angles of its model 'attitude'");
  return c;
}

}  // namespace

bool is_papers_problem(const Problem& p) {
  const Problem& a = attitude::problem();
  if (!p.symbols || !(*p.symbols == *a.symbols)) return false;
  if (p.momenta != a.momenta || p.parameters != a.parameters || p.state_functions != a.state_functions ||
      p.pairs != a.pairs || p.complete != a.complete || p.gauges != a.gauges)
    return false;
  if (!same_rules(p.state_function_rules, a.state_function_rules) || !same_plan(p.plan, a.plan)) return false;
  return p.hamiltonian.size() == a.hamiltonian.size() &&
         std::equal(p.hamiltonian.begin(), p.hamiltonian.end(), a.hamiltonian.begin());
}

std::optional<Problem> theory_model(const SeriesDocument& doc, std::string_view source) {
  for (const auto& [key, value] : doc.properties)
    if (key == "model") return read_model(value, "<model of " + std::string(source) + ">");
  return std::nullopt;
}

std::string theory_latex_document(const SeriesDocument& doc, const DocumentOptions& options, std::string_view source) {
  const Choice c = choose(doc, source);
  if (c.papers) return attitude::theory_latex_document(doc, options);
  return problem_latex_document(*c.model, doc, options);
}

std::string series_latex_equation(const SeriesDocument& doc, const std::string& name, std::string_view source) {
  const Series* f = doc.find(name);
  if (!f) throw std::invalid_argument("no series '" + name + "' in " + std::string(source));
  const Choice c = choose(doc, source);
  if (c.papers)
    return latex_equation(attitude::latex_left_side(name), *f, attitude::latex_notation(attitude::variables_of(name)));
  return problem_latex_equation(*c.model, name, *f);
}

}  // namespace deprit
