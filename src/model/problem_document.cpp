#include "deprit/model/problem_document.hpp"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <set>
#include <stdexcept>

#include "deprit/io/latex.hpp"

namespace deprit {

namespace {

// A series name of a problem's theory, taken apart: "K2_4" is {K, 2, "4"}, "T1_direct_mu"
// {direct, 1, "mu"}, "n_theta" {frequency, 0, "theta"}.
struct SeriesName {
  enum Kind { none, hamiltonian, normal_form, generator, frequency, rate, direct, inverse } kind = none;
  int stage = 0;
  std::string rest;  // the index, the angle or the coordinate
};

// The pieces appended in turn (GCC 12 misreports -Wrestrict on a "literal" + std::string chain).
std::string cat(std::initializer_list<std::string_view> pieces) {
  std::string out;
  for (std::string_view piece : pieces) out += piece;
  return out;
}

bool starts_with(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// A decimal index written as std::to_string writes it ("0", "12"; not "012" or "").
bool is_index(std::string_view s) {
  if (s.empty() || s.size() > 9 || (s.size() > 1 && s[0] == '0')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool is_angle(const Problem& p, const std::string& name) {
  return std::any_of(p.pairs.begin(), p.pairs.end(), [&](const auto& pair) { return pair.first == name; });
}

bool is_coordinate(const Problem& p, const std::string& name) {
  return std::any_of(p.pairs.begin(), p.pairs.end(),
                     [&](const auto& pair) { return pair.first == name || pair.second == name; });
}

// "<s>_" after a one-letter prefix: the stage s in 1 … the number of stages, and the rest.
bool stage_prefix(const Problem& p, std::string_view name, int& stage, std::string_view& rest) {
  const auto underscore = name.find('_');
  if (underscore == std::string_view::npos || !is_index(name.substr(0, underscore))) return false;
  stage = std::stoi(std::string(name.substr(0, underscore)));
  rest = name.substr(underscore + 1);
  return stage >= 1 && static_cast<std::size_t>(stage) <= p.plan.size();
}

SeriesName parse(const Problem& p, const std::string& name) {
  SeriesName out;
  const std::string_view n = name;
  if (n.empty()) return out;
  int stage = 0;
  std::string_view rest;
  if (starts_with(n, "H_") && is_index(n.substr(2))) return {SeriesName::hamiltonian, 0, name.substr(2)};
  if (starts_with(n, "n_") && is_angle(p, name.substr(2))) return {SeriesName::frequency, 0, name.substr(2)};
  if (starts_with(n, "rate_") && is_coordinate(p, name.substr(5))) return {SeriesName::rate, 0, name.substr(5)};
  if ((n[0] == 'K' || n[0] == 'W') && stage_prefix(p, n.substr(1), stage, rest) && is_index(rest))
    return {n[0] == 'K' ? SeriesName::normal_form : SeriesName::generator, stage, std::string(rest)};
  if (n[0] == 'T' && stage_prefix(p, n.substr(1), stage, rest)) {
    for (const auto& [prefix, kind] : {std::pair{std::string_view("direct_"), SeriesName::direct},
                                       std::pair{std::string_view("inverse_"), SeriesName::inverse}})
      if (starts_with(rest, prefix) && is_coordinate(p, std::string(rest.substr(prefix.size()))))
        return {kind, stage, std::string(rest.substr(prefix.size()))};
  }
  return out;
}

// The model's own LaTeX may come from a theory file: only what can merely typeset.
void require_safe_notation(const Problem& p) {
  auto check = [&](const std::map<std::string, std::string>& table, const char* key) {
    for (const auto& [name, tex] : table)
      if (!is_safe_latex_math(tex))
        throw std::invalid_argument("the model '" + p.name + "' typesets '" + name + "' ([latex] " + key +
                                    ") with LaTeX other than letters, braces and the math commands of "
                                    "is_safe_latex_math: refused, so that no model can run a command");
  };
  check(p.notation.names, "names");
  check(p.notation.circle_angles, "circle_angles");
}

std::string name_in(const LatexNotation& notation, const std::string& name) {
  auto it = notation.names.find(name);
  return it == notation.names.end() ? latex_escape_math(name) : it->second;
}

// "$a$", "$a$ and $b$", "$a$, $b$ and $c$".
std::string math_list(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += cat({i == 0 ? "" : i + 1 == items.size() ? " and " : ", ", "$", items[i], "$"});
  return out;
}

}  // namespace

const char* latex_document_preamble() {
  return R"(\documentclass[10pt]{article}
\usepackage[a4paper,margin=2cm]{geometry}
\usepackage{amsmath,amssymb}
\allowdisplaybreaks
\setlength{\parindent}{0pt}
\setlength{\parskip}{4pt}
)";
}

bool is_safe_latex_math(std::string_view tex) {
  static const std::set<std::string_view> kWords = {
      "alpha", "beta", "gamma", "delta", "epsilon", "varepsilon", "zeta", "eta", "theta", "vartheta", "iota",
      "kappa", "varkappa", "lambda", "mu", "nu", "xi", "pi", "varpi", "rho", "varrho", "sigma", "varsigma", "tau",
      "upsilon", "phi", "varphi", "chi", "psi", "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma",
      "Upsilon", "Phi", "Psi", "Omega", "ell", "hbar", "imath", "jmath", "partial", "nabla", "infty", "prime",
      "star", "ast", "circ", "bullet", "dagger", "mathrm", "mathit", "mathbf", "mathsf", "mathtt", "mathcal",
      "mathbb", "mathfrak", "boldsymbol", "operatorname", "text", "bar", "tilde", "hat", "check", "breve",
      "acute", "grave", "dot", "ddot", "vec", "widetilde", "widehat", "overline", "underline"};
  constexpr std::string_view kPlain = " '_^()[],.+-*/|<>=";
  constexpr std::string_view kEscaped = ",;:!{}|";
  if (tex.empty() || tex.size() > 128) return false;
  int depth = 0;
  for (std::size_t i = 0; i < tex.size(); ++i) {
    const char ch = tex[i];
    if (std::isalnum(static_cast<unsigned char>(ch)) || kPlain.find(ch) != std::string_view::npos) continue;
    if (ch == '{') {
      ++depth;
    } else if (ch == '}') {
      if (--depth < 0) return false;
    } else if (ch == '\\') {
      if (i + 1 == tex.size()) return false;
      if (kEscaped.find(tex[i + 1]) != std::string_view::npos) {
        ++i;
        continue;
      }
      std::size_t j = i + 1;
      while (j < tex.size() && std::isalpha(static_cast<unsigned char>(tex[j]))) ++j;
      if (!kWords.count(tex.substr(i + 1, j - i - 1))) return false;
      i = j - 1;
    } else {
      return false;
    }
  }
  return depth == 0;
}

int problem_variables_of(const Problem& p, const std::string& name) {
  const SeriesName s = parse(p, name);
  switch (s.kind) {
    case SeriesName::hamiltonian:
    case SeriesName::rate:
      return 0;
    case SeriesName::normal_form:
    case SeriesName::generator:
    case SeriesName::direct:
      return s.stage;
    case SeriesName::inverse:
      return s.stage - 1;
    case SeriesName::frequency:
      return static_cast<int>(p.plan.size());
    case SeriesName::none:
      break;
  }
  return -1;
}

std::string problem_latex_left_side(const Problem& p, const std::string& name) {
  require_safe_notation(p);
  const SeriesName s = parse(p, name);
  const std::string stage = p.plan.size() == 1 ? "" : cat({"^{(", std::to_string(s.stage), ")}"});
  switch (s.kind) {
    case SeriesName::hamiltonian:
      return "H_{" + s.rest + "}";
    case SeriesName::normal_form:
      return "K" + stage + "_{" + s.rest + "}";
    case SeriesName::generator:
      return "W" + stage + "_{" + s.rest + "}";
    case SeriesName::frequency:
      return cat({"n_{", name_in(p.latex_notation(0), s.rest), "}"});
    case SeriesName::rate:
      return cat({"\\dot{", name_in(p.latex_notation(0), s.rest), "}"});
    case SeriesName::direct:
    case SeriesName::inverse: {
      // Each series is the difference Δ: the direct one old − new in the new variables.
      const std::string from = name_in(p.latex_notation(s.stage - 1), s.rest),
                        to = name_in(p.latex_notation(s.stage), s.rest);
      return s.kind == SeriesName::direct ? from + " - " + to : to + " - " + from;
    }
    case SeriesName::none:
      break;
  }
  return cat({"\\text{", latex_escape_text(name), "}"});
}

std::string problem_latex_equation(const Problem& p, const std::string& name, const Series& f) {
  const int variables = problem_variables_of(p, name);
  return latex_equation(problem_latex_left_side(p, name), f, p.latex_notation(variables < 0 ? 0 : variables));
}

std::string problem_latex_document(const Problem& p, const SeriesDocument& doc, const DocumentOptions& options) {
  require_safe_notation(p);
  const std::string model = "the model '" + p.name + "'";
  if (!doc.symbols || !p.symbols || !(*doc.symbols == *p.symbols))
    throw std::invalid_argument("the theory's series are not over the symbols and angles of " + model);
  int order = -1;
  while (doc.find(cat({"K1_", std::to_string(order + 1)}))) ++order;
  if (order < 0) throw std::invalid_argument("not a theory of " + model + ": it lacks K1_0");
  const std::size_t stages = p.plan.size();
  const std::string name = latex_escape_text(p.name);
  std::vector<LatexNotation> notation;
  for (std::size_t s = 0; s <= stages; ++s) notation.push_back(p.latex_notation(static_cast<int>(s)));
  auto typeset = [&](std::size_t stage, const std::string& symbol) { return name_in(notation[stage], symbol); };
  auto stage_name = [&](std::size_t s, const std::string& symbol) {
    return cat({stages == 1 ? "K" : cat({"K^{(", std::to_string(s), ")}"}), symbol});
  };

  std::string out = latex_document_preamble();
  const std::string title =
      options.title.empty()
          ? cat({"deprit: the theory of order ", std::to_string(order), " of the model \\texttt{", name, "}"})
          : options.title;
  out += "\\title{" + title + "}\n\\author{}\n\\date{}\n\\begin{document}\n\\maketitle\n\n";
  out += cat({"Generated by \\texttt{deprit latex} from the exact series of the theory of order ",
              std::to_string(order), " of the model \\texttt{", name, "}"});
  if (p.description.empty())
    out += ".";
  else
    out += cat({": ", latex_escape_text(p.description), p.description.back() == '.' ? "" : "."});
  out += " The Hamiltonian is $\\mathcal{H} = \\sum_m \\varepsilon^m H_m/m!$, so each term carries the factor $m!$ "
         "of its order.";
  std::vector<std::string> pairs;
  for (const auto& [q, m] : p.pairs) pairs.push_back(cat({"(", typeset(0, q), ", ", typeset(0, m), ")"}));
  out += cat({" The canonical pairs are ", math_list(pairs), "."});
  std::vector<std::string> parameters;
  for (const auto& x : p.parameters) {
    const auto i = p.symbols->find_symbol(x);
    const auto circle = i ? p.symbols->circle_of(*i) : std::nullopt;
    if (!circle)
      parameters.push_back(typeset(0, x));
    else if (circle->cos_index == *i)
      parameters.push_back("\\cos " + notation[0].circle_angles.at(x));
  }
  if (!parameters.empty())
    out += cat({" ", math_list(parameters), parameters.size() == 1 ? " is a parameter." : " are parameters."});
  std::string plan;
  for (std::size_t s = 1; s <= stages; ++s)
    plan += cat({s == 1 ? "" : s == stages ? " and " : ", ", "stage ", std::to_string(s), " averages $",
                 typeset(s - 1, p.plan[s - 1].angle), "$"});
  if (stages == 1)
    out += cat({" The Lie transform averages $", typeset(0, p.plan[0].angle), "$; a prime marks the mean variables"});
  else
    out += cat({" In order, ", plan, "; the variables after stage $s$ carry $s$ primes"});
  out += p.notation.max_primes.empty() ? "." : " (fewer where the model says a transformation leaves them unchanged).";
  for (const auto& [key, value] : doc.properties) {
    if (key != "gauge") continue;
    out += cat({" Gauge \\texttt{", latex_escape_text(value), "}"});
    if (value == kZeroMeanGauge) {
      out += ": every generator has zero mean over the angle it eliminates.";
      continue;
    }
    if (std::find(p.gauges.begin(), p.gauges.end(), value) == p.gauges.end()) {
      out += ".";
      continue;
    }
    std::string rules;
    for (std::size_t s = 1; s <= stages; ++s) {
      const StageGauge g = p.plan[s - 1].gauge(value);
      if (g.is_zero_mean()) continue;
      std::vector<std::string> terms;
      for (int m : g.even_harmonics_at_zero)
        terms.push_back(
            cat({"W", stages == 1 ? "" : cat({"^{(", std::to_string(s), ")}"}), "_{", std::to_string(m), "}"}));
      const std::string angle = typeset(s - 1, p.plan[s - 1].angle);
      rules += cat({rules.empty() ? "" : "; ", "in stage ", std::to_string(s), " the part of ", math_list(terms),
                    " free of $", angle, "$ is the value at $", angle, " = 0$ of its even harmonics"});
    }
    out += rules.empty() ? ": every generator has zero mean over the angle it eliminates."
                         : ": " + rules + "; every other generator term has zero mean.";
  }
  out += "\n\n";

  auto section = [&](const std::string& heading, const std::string& text) {
    out += "\\section*{" + heading + "}\n" + text + (text.empty() ? "" : "\n\n");
  };
  auto equation = [&](const std::string& series) {
    const Series* f = doc.find(series);
    if (!f) return;
    const int variables = problem_variables_of(p, series);
    out += latex_equation(problem_latex_left_side(p, series), *f,
                          notation[static_cast<std::size_t>(variables < 0 ? 0 : variables)]);
  };
  auto each = [&](const std::string& prefix, int first) {
    for (int m = first; doc.find(prefix + std::to_string(m)); ++m) equation(prefix + std::to_string(m));
  };
  auto any = [&](const std::vector<std::string>& names) {
    return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return doc.find(n) != nullptr; });
  };
  // The canonical coordinates in the order of the theory's names: the angles, then the
  // momenta, in pair order.
  std::vector<std::string> coordinates;
  for (const auto& pair : p.pairs) coordinates.push_back(pair.first);
  for (const auto& pair : p.pairs) coordinates.push_back(pair.second);

  section("The Hamiltonian", "In the original variables.");
  each("H_", 0);
  for (std::size_t s = 1; s <= stages; ++s) {
    const std::string angle = typeset(s - 1, p.plan[s - 1].angle);
    section(cat({stages == 1 ? "Averaging" : cat({"Stage ", std::to_string(s), ": averaging"}), " of $", angle,
                 "$, the normal form"}),
            cat({"$", stage_name(s, "_m"), "$, free of $", angle, "$."}));
    each(cat({"K", std::to_string(s), "_"}), 0);
  }
  std::vector<std::string> frequencies, definitions;
  for (std::size_t i = 0; i < p.symbols->symbol_count(); ++i)
    for (const auto& [q, m] : p.pairs)
      if (m == p.symbols->symbols()[i]) {
        frequencies.push_back("n_" + q);
        definitions.push_back(cat({"n_{", typeset(0, q), "} = \\partial K/\\partial ", typeset(stages, m)}));
      }
  if (any(frequencies)) {
    section("Frequencies", math_list(definitions) + ", of $K = \\sum_m " + stage_name(stages, "_m") +
                               "/m!$ in the variables of the last stage, so that each angle $q$ of those variables "
                               "moves as $q_0 + n_q t$.");
    for (const auto& f : frequencies) equation(f);
  }
  if (!options.brief) {
    std::vector<std::string> generators, transformations, rates;
    for (std::size_t s = 1; s <= stages; ++s) {
      generators.push_back(cat({"W", std::to_string(s), "_1"}));
      for (const char* direction : {"_direct_", "_inverse_"})
        for (const auto& c : coordinates) transformations.push_back(cat({"T", std::to_string(s), direction, c}));
    }
    for (const auto& c : coordinates) rates.push_back("rate_" + c);
    if (any(generators)) {
      section("Generators",
              stages == 1 ? "$W_m$ of the Lie transform." : "$W^{(s)}_m$ of the Lie transform of stage $s$.");
      for (std::size_t s = 1; s <= stages; ++s) each(cat({"W", std::to_string(s), "_"}), 1);
    }
    if (any(transformations)) {
      section("Transformation equations",
              "Direct (mean to osculating) and inverse (osculating to mean), each the difference between the two sets "
              "of variables as a function of the variables on the right of the transformation.");
      for (const auto& t : transformations) equation(t);
    }
    if (any(rates)) {
      section("Equations of motion", "Hamilton's equations of $\\mathcal{H}$ in the original variables.");
      for (const auto& r : rates) equation(r);
    }
  }
  out += "\\end{document}\n";
  return out;
}

}  // namespace deprit
