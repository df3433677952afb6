#include "deprit/io/model_file.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>

#include <toml++/toml.h>

#include "deprit/io/expression.hpp"
#include "deprit/io/input_file.hpp"
#include "deprit/io/text.hpp"
#include "deprit/model/problem_document.hpp"

namespace deprit {

bool is_model_identifier(std::string_view name) {
  if (name.empty() || name.size() > 32 || is_reserved_word(name)) return false;
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  if (!letter(name[0])) return false;
  return std::all_of(name.begin(), name.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9') || c == '_'; });
}

namespace {

struct Position {
  std::size_t line = 1, column = 1;
};
Position at(const toml::source_region& r) {
  return {r.begin.line == 0 ? 1 : static_cast<std::size_t>(r.begin.line),
          r.begin.column == 0 ? 1 : static_cast<std::size_t>(r.begin.column)};
}

enum class Role { momentum, parameter, state_function, angle };
const char* role_name(Role r) {
  switch (r) {
    case Role::momentum: return "a momentum";
    case Role::parameter: return "a parameter";
    case Role::state_function: return "a state function";
    default: return "an angle";
  }
}

bool is_gauge_name(std::string_view name) {
  if (name.empty() || name.size() > 32) return false;
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  if (!letter(name[0])) return false;
  return std::all_of(name.begin(), name.end(),
                     [&](char c) { return letter(c) || (c >= '0' && c <= '9') || c == '_' || c == '-'; });
}

class Reader {
 public:
  Reader(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  Problem read() {
    refuse_non_ascii();
    toml::table root;
    try {
      root = toml::parse(text_, source_);
    } catch (const toml::parse_error& e) {
      fail(at(e.source()), std::string(e.description()));
    }
    only_keys(root, {"format", "name", "description", "symbols", "derivatives", "values", "chart", "hamiltonian", "gauges", "plan",
               "latex"},
              "the model");
    const toml::node* format = root.get("format");
    if (!format) fail({}, std::string("missing key format = \"") + kModelFormat + "\"");
    if (string_of(*format, "format") != kModelFormat)
      fail(at(format->source()), "unknown format '" + string_of(*format, "format") + "' (expected " + kModelFormat + ")");
    const toml::node* name = root.get("name");
    if (!name) fail({}, "missing key name = \"...\", the model's name");
    problem_.name = identifier(*name, "the model's name");
    if (const toml::node* d = root.get("description")) problem_.description = string_of(*d, "description");

    read_symbols(required_table(root, "symbols", {}));
    read_derivatives(root.get("derivatives"));
    read_values(root.get("values"));
    read_chart(root.get("chart"));
    read_hamiltonian(required_table(root, "hamiltonian", {}));
    read_gauges(root.get("gauges"));
    read_plan(root.get("plan"));
    read_latex(root.get("latex"));
    try {
      validate(problem_);
    } catch (const std::invalid_argument& e) {
      fail({}, e.what());
    }
    problem_.text = std::string(text_);
    return std::move(problem_);
  }

 private:
  std::string_view text_;
  std::string source_;
  Problem problem_;
  std::map<std::string, std::pair<Role, Position>> names_;
  std::map<std::string, Position> state_function_positions_, momentum_positions_;

  [[noreturn]] void fail(Position p, const std::string& message) const {
    throw ParseError(source_, p.line, p.column, message);
  }

  // Model files are ASCII: names are identifiers, expressions and LaTeX macros ASCII. The
  // check also keeps non-ASCII text away from toml++ 3.3, whose Unicode whitespace tables
  // reach an unreachable point on some code points (U+00F3 among them; found by
  // tests/fuzz/fuzz_model_file), which is undefined behaviour in a release build.
  void refuse_non_ascii() const {
    Position p;
    for (unsigned char c : text_) {
      if (c >= 0x80) fail(p, "non-ASCII byte (model files are ASCII text)");
      if (c == '\n') {
        ++p.line;
        p.column = 1;
      } else {
        ++p.column;
      }
    }
  }

  void only_keys(const toml::table& t, std::initializer_list<std::string_view> keys, const std::string& where) const {
    for (auto&& [k, v] : t)
      if (std::find(keys.begin(), keys.end(), k.str()) == keys.end()) {
        std::string list;
        for (auto key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
        fail(at(k.source()), "unknown key '" + std::string(k.str()) + "' in " + where + " (expected " + list + ")");
      }
  }

  const toml::table& table_of(const toml::node& n, const std::string& what) const {
    if (!n.is_table()) fail(at(n.source()), what + " must be a table");
    return *n.as_table();
  }
  const toml::table& required_table(const toml::table& parent, const char* key, Position where) const {
    const toml::node* n = parent.get(key);
    if (!n) fail(where, std::string("missing table [") + key + "]");
    return table_of(*n, std::string("[") + key + "]");
  }
  const toml::array& array_of(const toml::node& n, const std::string& what) const {
    if (!n.is_array()) fail(at(n.source()), what + " must be an array");
    return *n.as_array();
  }
  std::string string_of(const toml::node& n, const std::string& what) const {
    if (!n.is_string()) fail(at(n.source()), what + " must be a string");
    return n.as_string()->get();
  }
  std::string identifier(const toml::node& n, const std::string& what) const {
    std::string s = string_of(n, what);
    if (!is_model_identifier(s))
      fail(at(n.source()), "'" + s + "' is not a valid name for " + what +
                               ": a letter, then letters, digits or '_', at most 32 characters, not cos or sin");
    return s;
  }
  std::int64_t integer_of(const toml::node& n, const std::string& what) const {
    if (!n.is_integer()) fail(at(n.source()), what + " must be an integer");
    return n.as_integer()->get();
  }

  // Where the string's first character is: after the opening quote(s), and after the
  // newline that TOML trims at the start of a multi-line string. Exact for literal strings
  // and for basic strings without escapes.
  TextOrigin origin_of(const toml::node& n) const {
    Position p = at(n.source());
    std::size_t offset = 0;
    for (std::size_t line = 1; line < p.line && offset < text_.size(); ++offset)
      if (text_[offset] == '\n') ++line;
    for (std::size_t column = 1; column < p.column && offset < text_.size(); ++offset)
      if ((static_cast<unsigned char>(text_[offset]) & 0xC0) != 0x80) ++column;
    const std::string_view rest = text_.substr(std::min(offset, text_.size()));
    TextOrigin o{source_, p.line, p.column};
    if (rest.rfind("\"\"\"", 0) == 0 || rest.rfind("'''", 0) == 0) {
      o.column += 3;
      if (rest.substr(3).rfind("\n", 0) == 0 || rest.substr(3).rfind("\r\n", 0) == 0) {
        ++o.line;
        o.column = 1;
      }
    } else if (!rest.empty() && (rest[0] == '"' || rest[0] == '\'')) {
      o.column += 1;
    }
    return o;
  }

  Series expression(const toml::node& n, const std::string& what) const {
    return parse_expression(string_of(n, what), problem_.symbols, origin_of(n));
  }

  // A list of names of one role, declared once across symbols and angles.
  std::vector<std::string> declare(const toml::table& t, const char* key, Role role, bool required, Position where) {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail(where, std::string("missing key ") + key + " in [symbols]");
      return out;
    }
    for (const toml::node& e : array_of(*n, key)) {
      const std::string name = identifier(e, std::string(role_name(role)).substr(role == Role::angle ? 3 : 2));
      auto [it, fresh] = names_.emplace(name, std::pair{role, at(e.source())});
      if (!fresh)
        fail(at(e.source()), "'" + name + "' is already declared as " + role_name(it->second.first) + " at line " +
                                 std::to_string(it->second.second.line));
      out.push_back(name);
      if (role == Role::state_function) state_function_positions_[name] = at(e.source());
      if (role == Role::momentum) momentum_positions_[name] = at(e.source());
    }
    return out;
  }

  std::optional<Role> role_of(const std::string& name) const {
    auto it = names_.find(name);
    if (it == names_.end()) return std::nullopt;
    return it->second.first;
  }

  // [c, s] or [angle, momentum]: two strings.
  std::pair<std::string, std::string> two_names(const toml::node& e, const std::string& what) const {
    const toml::array& a = array_of(e, what);
    if (a.size() != 2 || !a[0].is_string() || !a[1].is_string())
      fail(at(e.source()), what + " must be a pair of two names, e.g. [\"theta\", \"J\"]");
    return {a[0].as_string()->get(), a[1].as_string()->get()};
  }

  void read_symbols(const toml::table& t) {
    const Position where = at(t.source());
    only_keys(t, {"momenta", "parameters", "state_functions", "angles", "canonical_pairs", "circle_pairs"}, "[symbols]");
    problem_.momenta = declare(t, "momenta", Role::momentum, true, where);
    problem_.parameters = declare(t, "parameters", Role::parameter, false, where);
    problem_.state_functions = declare(t, "state_functions", Role::state_function, false, where);
    const std::vector<std::string> angles = declare(t, "angles", Role::angle, true, where);
    if (problem_.momenta.empty()) fail(at(t.get("momenta")->source()), "momenta must name at least one momentum");

    const toml::node* pairs = t.get("canonical_pairs");
    if (!pairs) fail(where, "missing key canonical_pairs in [symbols]: the (angle, momentum) pairs");
    std::map<std::string, std::string> angle_of, momentum_of;
    for (const toml::node& e : array_of(*pairs, "canonical_pairs")) {
      const auto [q, p] = two_names(e, "a canonical pair");
      const toml::node& qn = *e.as_array()->get(0);
      const toml::node& pn = *e.as_array()->get(1);
      if (role_of(q) != Role::angle)
        fail(at(qn.source()), "'" + q + "' is not a declared angle: a canonical pair is [angle, momentum]");
      if (role_of(p) != Role::momentum)
        fail(at(pn.source()), "'" + p + "' is not a declared momentum: a canonical pair is [angle, momentum]");
      if (momentum_of.count(q)) fail(at(qn.source()), "the angle '" + q + "' is already in a canonical pair");
      if (angle_of.count(p)) fail(at(pn.source()), "the momentum '" + p + "' is already in a canonical pair");
      momentum_of[q] = p;
      angle_of[p] = q;
      problem_.pairs.emplace_back(q, p);
    }
    for (const auto& m : problem_.momenta)
      if (!angle_of.count(m))
        fail(momentum_positions_[m], "the momentum '" + m + "' has no angle: add [\"<angle>\", \"" + m +
                                         "\"] to canonical_pairs");
    for (const auto& a : angles)
      if (!momentum_of.count(a))
        fail(names_[a].second, "the angle '" + a + "' has no momentum: add [\"" + a +
                                   "\", \"<momentum>\"] to canonical_pairs");

    std::vector<std::pair<std::string, std::string>> circles;
    std::map<std::string, bool> in_circle;
    if (const toml::node* c = t.get("circle_pairs"))
      for (const toml::node& e : array_of(*c, "circle_pairs")) {
        const auto [cs, sn] = two_names(e, "a circle pair");
        for (std::size_t k = 0; k < 2; ++k) {
          const std::string& x = k == 0 ? cs : sn;
          const Position p = at(e.as_array()->get(k)->source());
          const auto r = role_of(x);
          if (!r) fail(p, "unknown symbol '" + x + "' in a circle pair");
          if (*r != Role::parameter && *r != Role::state_function)
            fail(p, "'" + x + "' is " + role_name(*r) + ": a circle pair (cos, sin) holds parameters or state functions");
          if (in_circle[x]) fail(p, "'" + x + "' is already in a circle pair");
          in_circle[x] = true;
        }
        if (role_of(cs) != role_of(sn))
          fail(at(e.source()), "the circle pair (" + cs + ", " + sn + ") mixes a parameter and a state function");
        circles.emplace_back(cs, sn);
      }
    std::vector<std::string> symbols = problem_.momenta;
    symbols.insert(symbols.end(), problem_.parameters.begin(), problem_.parameters.end());
    symbols.insert(symbols.end(), problem_.state_functions.begin(), problem_.state_functions.end());
    try {
      problem_.symbols = SymbolSet::make(symbols, angles, circles);
    } catch (const std::invalid_argument& e) {
      fail(where, e.what());
    }
  }

  void read_derivatives(const toml::node* node) {
    std::map<std::string, std::map<std::string, std::pair<Series, Position>>> rules;
    if (node) {
      const toml::table& t = table_of(*node, "[derivatives]");
      for (auto&& [k, v] : t) {
        const std::string f(k.str());
        if (role_of(f) != Role::state_function)
          fail(at(k.source()), "'" + f + "' is not a declared state function: [derivatives] gives ∂f/∂p of state functions");
        StateFunctionRule rule{f, {}};
        for (auto&& [pk, pv] : table_of(v, "the derivatives of '" + f + "'")) {
          const std::string p(pk.str());
          if (role_of(p) != Role::momentum)
            fail(at(pk.source()), "'" + p + "' is not a declared momentum: state functions are functions of the momenta");
          Series d = expression(pv, "the derivative of '" + f + "' by '" + p + "'");
          for (std::size_t a = 0; a < problem_.symbols->angle_count(); ++a)
            if (depends_on_angle(d, a))
              fail(origin_position(pv), "the derivative of '" + f + "' by '" + p + "' depends on the angle '" +
                                            problem_.symbols->angles()[a] + "': a state function is a function of the momenta");
          rules[f].insert_or_assign(p, std::pair<Series, Position>{d, origin_position(pv)});
          rule.derivatives.emplace_back(p, std::move(d));
        }
        problem_.state_function_rules.push_back(std::move(rule));
      }
    }
    for (const auto& f : problem_.state_functions)
      if (!rules.count(f))
        fail(state_function_positions_[f], "the state function '" + f + "' has no derivative rule: add [derivatives." +
                                               f + "] with ∂" + f + "/∂p for the momenta p it depends on");
    // The derivative of c² + s² = 1: c ∂c/∂p + s ∂s/∂p = 0 for every momentum p.
    for (const auto& pair : problem_.symbols->circle_pairs()) {
      const std::string &c = problem_.symbols->symbols()[pair.cos_index], &s = problem_.symbols->symbols()[pair.sin_index];
      if (role_of(c) != Role::state_function) continue;
      for (const auto& p : problem_.momenta) {
        const auto dc = rules[c].find(p), ds = rules[s].find(p);
        Series check(problem_.symbols);
        std::optional<Position> where;
        if (dc != rules[c].end()) {
          check += Series::symbol(problem_.symbols, c) * dc->second.first;
          where = dc->second.second;
        }
        if (ds != rules[s].end()) {
          check += Series::symbol(problem_.symbols, s) * ds->second.first;
          if (!where || ds->second.second.line > where->line ||
              (ds->second.second.line == where->line && ds->second.second.column > where->column))
            where = ds->second.second;
        }
        if (!check.is_zero())
          fail(*where, "the derivatives of (" + c + ", " + s + ") by '" + p + "' contradict " + c + "^2 + " + s +
                           "^2 = 1: " + c + "*d" + c + "/d" + p + " + " + s + "*d" + s + "/d" + p + " = " +
                           to_text(check) + ", not 0");
      }
    }
    try {
      (void)problem_.phase_space();
    } catch (const std::invalid_argument& e) {
      fail(node ? at(node->source()) : Position{}, e.what());
    }
  }

  Position origin_position(const toml::node& n) const {
    const TextOrigin o = origin_of(n);
    return {o.line, o.column};
  }

  void read_hamiltonian(const toml::table& t) {
    const Position where = at(t.source());
    std::map<int, const toml::node*> terms;
    const toml::node* complete = nullptr;
    for (auto&& [k, v] : t) {
      const std::string key(k.str());
      if (key == "complete") {
        complete = &v;
        continue;
      }
      const bool digits = key.size() > 2 && key.size() <= 4 && key.rfind("H_", 0) == 0 &&
                          std::all_of(key.begin() + 2, key.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
                          (key.size() == 3 || key[2] != '0');
      if (!digits) fail(at(k.source()), "unknown key '" + key + "' in [hamiltonian] (expected complete, H_0, H_1, …)");
      terms[std::stoi(key.substr(2))] = &v;
    }
    if (!complete)
      fail(where, "missing key complete in [hamiltonian]: true when every later H_m is zero, false when the listed "
                  "terms are a truncated expansion");
    if (!complete->is_boolean()) fail(at(complete->source()), "complete must be true or false");
    problem_.complete = complete->as_boolean()->get();
    if (terms.empty()) fail(where, "the Hamiltonian has no terms: add H_0 = \"...\"");
    int expected = 0;
    for (const auto& [m, node] : terms) {
      if (m != expected)
        fail(at(node->source()), "H_" + std::to_string(m) + " without H_" + std::to_string(expected) +
                                     ": the terms are H_0, H_1, … without gaps (write \"0\" for a zero term)");
      problem_.hamiltonian.push_back(expression(*node, "H_" + std::to_string(m)));
      ++expected;
    }
  }

  void read_gauges(const toml::node* node) {
    problem_.gauges = {kZeroMeanGauge};
    if (!node) return;
    for (auto&& [k, v] : table_of(*node, "[gauges]")) {
      const std::string g(k.str());
      if (g == kZeroMeanGauge) fail(at(k.source()), "the gauge zero-mean is always there and cannot be redefined");
      if (!is_gauge_name(g)) fail(at(k.source()), "'" + g + "' is not a valid gauge name: a letter, then letters, digits, '_' or '-'");
      (void)string_of(v, "the description of the gauge '" + g + "'");
      problem_.gauges.push_back(g);
    }
  }

  void read_plan(const toml::node* node) {
    if (!node)
      fail({}, "the averaging plan names no angle: add a [[plan]] table with angle = \"...\" for each stage");
    const toml::array& stages = array_of(*node, "plan (write [[plan]] tables)");
    if (stages.empty()) fail(at(node->source()), "the averaging plan names no angle");
    std::map<std::string, std::size_t> averaged;
    for (const toml::node& e : stages) {
      const toml::table& t = table_of(e, "a stage of the plan");
      const std::size_t stage = problem_.plan.size() + 1;
      const std::string where = "stage " + std::to_string(stage) + " of the plan";
      only_keys(t, {"angle", "gauges"}, where);
      const toml::node* angle = t.get("angle");
      if (!angle) fail(at(t.source()), where + " names no angle: add angle = \"...\"");
      StagePlan plan{string_of(*angle, "angle"), {}};
      if (role_of(plan.angle) != Role::angle)
        fail(at(angle->source()), "'" + plan.angle + "' is not a declared angle, so " + where + " cannot average it");
      if (auto it = averaged.find(plan.angle); it != averaged.end())
        fail(at(angle->source()), "'" + plan.angle + "' is already averaged by stage " + std::to_string(it->second) +
                                      ": a stage cannot eliminate an angle that is gone");
      averaged[plan.angle] = stage;
      if (const toml::node* g = t.get("gauges"))
        for (auto&& [gk, gv] : table_of(*g, "the gauges of " + where)) {
          const std::string name(gk.str());
          if (std::find(problem_.gauges.begin(), problem_.gauges.end(), name) == problem_.gauges.end() ||
              name == kZeroMeanGauge)
            fail(at(gk.source()), "the gauge '" + name + "' is not declared in [gauges]");
          const toml::table& rule = table_of(gv, "the gauge '" + name + "' of " + where);
          only_keys(rule, {"even_harmonics_at_zero"}, "the gauge '" + name + "'");
          StageGauge sg;
          if (const toml::node* list = rule.get("even_harmonics_at_zero"))
            for (const toml::node& m : array_of(*list, "even_harmonics_at_zero")) {
              const std::int64_t k = integer_of(m, "a generator index");
              if (k < 1 || k > kMaxProblemOrder)
                fail(at(m.source()), "a generator index is between 1 and " + std::to_string(kMaxProblemOrder));
              sg.even_harmonics_at_zero.push_back(static_cast<int>(k));
            }
          plan.gauges.emplace_back(name, std::move(sg));
        }
      problem_.plan.push_back(std::move(plan));
    }
  }

  // [values]: each state function's value as a formula in the momenta, the parameters and
  // the state functions declared before it (so that the formulas can be evaluated in order).
  void read_values(const toml::node* node) {
    if (!node) return;
    const toml::table& t = table_of(*node, "[values]");
    if (problem_.state_functions.empty())
      fail(at(t.source()), "[values] gives the values of state functions, and the model declares none");
    std::vector<std::string> names = problem_.momenta;
    names.insert(names.end(), problem_.parameters.begin(), problem_.parameters.end());
    const std::size_t first = names.size();
    names.insert(names.end(), problem_.state_functions.begin(), problem_.state_functions.end());
    std::vector<std::optional<Formula>> values(problem_.state_functions.size());
    for (auto&& [k, v] : t) {
      const std::string f(k.str());
      const auto it = std::find(problem_.state_functions.begin(), problem_.state_functions.end(), f);
      if (it == problem_.state_functions.end())
        fail(at(k.source()), "'" + f + "' is not a declared state function: [values] gives their values");
      const auto index = static_cast<std::size_t>(it - problem_.state_functions.begin());
      Formula formula(string_of(v, "the value of '" + f + "'"), names, origin_of(v));
      for (std::size_t u : formula.uses())
        if (u >= first + index)
          fail(origin_position(v), "the value of '" + f + "' uses '" + names[u] +
                                       "': a value may use the momenta, the parameters and the state functions "
                                       "declared before it");
      values[index] = std::move(formula);
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!values[i])
        fail(at(t.source()), "[values] has no value for the state function '" + problem_.state_functions[i] +
                                 "': give all of them or none");
      problem_.state_values.push_back(std::move(*values[i]));
    }
  }

  // [chart]: Newton's coordinates for the mean state, each in place of a momentum, with its
  // value at a state (in the symbols) and the momentum back (in the other momenta, the
  // parameters and the chart's coordinates).
  void read_chart(const toml::node* node) {
    if (!node) return;
    const toml::table& t = table_of(*node, "[chart]");
    if (!problem_.state_functions.empty() && problem_.state_values.empty())
      fail(at(t.source()), "[chart] needs the state functions' [values]");
    std::vector<std::string> chart_names;
    for (auto&& [k, v] : t) {
      const std::string p(k.str());
      if (role_of(p) != Role::momentum)
        fail(at(k.source()), "'" + p + "' is not a momentum: a [chart] coordinate stands in for a momentum");
      const toml::table& entry = table_of(v, "the chart coordinate for '" + p + "'");
      only_keys(entry, {"coordinate", "value", "inverse"}, "the chart coordinate for '" + p + "'");
      const toml::node* name = entry.get("coordinate");
      if (!name) fail(at(entry.source()), "missing key coordinate = \"...\", the chart coordinate's name");
      const std::string c = identifier(*name, "a chart coordinate");
      if (role_of(c) || std::find(chart_names.begin(), chart_names.end(), c) != chart_names.end())
        fail(at(name->source()), "'" + c + "' is already a name of the model: a chart coordinate needs its own");
      chart_names.push_back(c);
      problem_.chart.push_back(ChartCoordinate{p, c, {}, {}});
    }
    const std::vector<std::string> names = problem_.chart_names();
    const std::size_t symbols = problem_.symbols->symbol_count();
    std::size_t k = 0;
    for (auto&& [key, v] : t) {
      ChartCoordinate& c = problem_.chart[k++];
      const toml::table& entry = *v.as_table();
      const std::string where = "the chart coordinate '" + c.name + "'";
      for (const char* formula : {"value", "inverse"})
        if (!entry.get(formula))
          fail(at(entry.source()), std::string("missing key ") + formula + " = \"...\" in " + where);
      const toml::node& value = *entry.get("value");
      c.value = Formula(string_of(value, "the value of " + where), names, origin_of(value));
      for (std::size_t u : c.value.uses())
        if (u >= symbols)
          fail(origin_position(value), "the value of " + where + " uses '" + names[u] +
                                           "': it is written in the momenta, the parameters and the state functions");
      const toml::node& inverse = *entry.get("inverse");
      c.inverse = Formula(string_of(inverse, "the inverse of " + where), names, origin_of(inverse));
      for (std::size_t u : c.inverse.uses()) {
        const std::string& n = names[u];
        const bool replaced = std::any_of(problem_.chart.begin(), problem_.chart.end(),
                                          [&](const ChartCoordinate& o) { return o.momentum == n; });
        if (replaced || role_of(n) == Role::state_function)
          fail(origin_position(inverse), "the inverse of " + where + " uses '" + n +
                                             "': it is written in the momenta the chart keeps, the parameters and "
                                             "the chart's coordinates");
      }
    }
  }

  // The model travels inside its theories and reaches their LaTeX: a name is math-mode
  // LaTeX from a short list of safe commands, refused here at its position.
  std::string latex_name(const toml::node& v) const {
    std::string tex = string_of(v, "a LaTeX name");
    if (!is_safe_latex_math(tex))
      fail(at(v.source()), "'" + tex + "' is not a LaTeX name deprit accepts: letters, digits, braces, _ ^ ' and the "
                                       "Greek letters, fonts and accents (docs/models.md)");
    return tex;
  }

  void read_latex(const toml::node* node) {
    if (!node) return;
    const toml::table& t = table_of(*node, "[latex]");
    only_keys(t, {"names", "circle_angles", "max_primes", "factor_order"}, "[latex]");
    auto known = [&](const toml::key& k) {
      if (!role_of(std::string(k.str())))
        fail(at(k.source()), "unknown symbol or angle '" + std::string(k.str()) + "' in [latex]");
      return std::string(k.str());
    };
    if (const toml::node* n = t.get("names"))
      for (auto&& [k, v] : table_of(*n, "names")) problem_.notation.names[known(k)] = latex_name(v);
    if (const toml::node* n = t.get("circle_angles"))
      for (auto&& [k, v] : table_of(*n, "circle_angles")) {
        const std::string c = known(k);
        const auto i = problem_.symbols->find_symbol(c);
        const auto pair = i ? problem_.symbols->circle_of(*i) : std::nullopt;
        if (!pair || pair->cos_index != *i) fail(at(k.source()), "'" + c + "' is not the cosine of a circle pair");
        problem_.notation.circle_angles[c] = latex_name(v);
      }
    if (const toml::node* n = t.get("max_primes"))
      for (auto&& [k, v] : table_of(*n, "max_primes")) {
        const std::int64_t m = integer_of(v, "max_primes");
        if (m < 0 || m > 30) fail(at(v.source()), "max_primes must be between 0 and 30");
        problem_.notation.max_primes[known(k)] = static_cast<int>(m);
      }
    if (const toml::node* n = t.get("factor_order"))
      for (const toml::node& e : array_of(*n, "factor_order")) {
        const std::string s = string_of(e, "a symbol");
        if (!problem_.symbols->find_symbol(s)) fail(at(e.source()), "unknown symbol '" + s + "' in factor_order");
        problem_.notation.factor_order.push_back(s);
      }
  }
};

}  // namespace

Problem read_model(std::string_view text, std::string_view source) { return Reader(text, source).read(); }

Problem read_model_file(const std::string& path) {
  return read_model(read_input_file(path, InputLimit{kMaxModelBytes}), path);
}

}  // namespace deprit
