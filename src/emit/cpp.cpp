#include "deprit/emit/cpp.hpp"

#include <gmpxx.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace deprit {

namespace {

// Concatenation through a stream: GCC 12 misreports -Wrestrict on "literal" + std::string.
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::ostringstream o;
  (o << ... << parts);
  return o.str();
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// The double nearest to q (ties to even): the coefficients of the straight-line code.
double nearest_double(const Rational& q) {
  constexpr std::int64_t exact = std::int64_t{1} << 53;
  if (q.is_small() && q.small_num() > -exact && q.small_num() < exact && q.small_den() < exact)
    return static_cast<double>(q.small_num()) / static_cast<double>(q.small_den());  // one correctly rounded division
  const mpq_class x = q.to_mpq();
  const double d = x.get_d();  // truncated towards zero
  if (mpq_class(d) == x) return d;
  const double e = std::nextafter(d, sgn(x) > 0 ? std::numeric_limits<double>::infinity()
                                                : -std::numeric_limits<double>::infinity());
  const mpq_class dd = abs(x - mpq_class(d)), de = abs(x - mpq_class(e));
  if (dd != de) return dd < de ? d : e;
  return (std::bit_cast<std::uint64_t>(d) & 1) == 0 ? d : e;
}

// The shortest literal that reads back as the double nearest to q.
std::string literal(const Rational& q) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, nearest_double(q));
  if (ec != std::errc()) throw std::logic_error("emit_cpp: cannot format a coefficient");
  std::string s(buf, end);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// An arithmetic expression of the straight-line code and the precedence of its top level.
struct Expr {
  std::string text;
  int level;  // 0: a literal or a variable, 1: a product, 2: a sum
};
std::string operand(const Expr& e) { return e.level == 2 ? "(" + e.text + ")" : e.text; }
Expr times(const Expr& a, const std::string& variable) { return {operand(a) + " * " + variable, 1}; }
// a + b, written a - |b| when b starts with a minus sign (exact: negation does not round).
Expr plus(const Expr& a, const Expr& b) {
  if (b.level < 2 && !b.text.empty() && b.text[0] == '-') return {a.text + " - " + b.text.substr(1), 2};
  return {a.text + " + " + operand(b), 2};
}

// Opcodes of the evaluation programs (mirrored in the emitted header).
enum Op : int { q_set, q_muladd, q_mul, h_set, h_muladd, h_mul, g_zero, g_add_h, g_add_k, r_add_g, r_add_cos, r_add_sin };

// One series for emission: trig argument → monomial in the non-Horner symbols →
// (exponent of Horner symbol 0, exponent of Horner symbol 1) → coefficient.
using HornerPoly = std::map<std::pair<int, int>, Rational>;
struct TrigKey {
  std::vector<int> multipliers;
  bool is_sin;
  bool operator<(const TrigKey& o) const { return std::tie(multipliers, is_sin) < std::tie(o.multipliers, o.is_sin); }
};
using Monomials = std::map<std::vector<int>, HornerPoly>;
using Layout = std::map<TrigKey, Monomials>;

class Emitter {
 public:
  Emitter(const std::vector<std::pair<std::string, Series>>& series, const CppModuleOptions& o) : series_(series), o_(o) {
    if (series.empty()) throw std::invalid_argument("emit_cpp: no series to emit");
    if (!is_identifier(o.name_space)) throw std::invalid_argument("emit_cpp: '" + o.name_space + "' is not a namespace name");
    symbols_ = series[0].second.symbols();
    for (const auto& c : symbols_->circle_pairs())
      if (horner_.size() < 2) horner_.push_back(c.cos_index);
    ns_ = symbols_->symbol_count();
    na_ = symbols_->angle_count();
    lo_.assign(ns_, 0);
    hi_.assign(ns_, 0);
    kmax_.assign(na_, 1);
    std::set<std::string> names;
    for (const auto& [name, s] : series) {
      if (!is_identifier(name)) throw std::invalid_argument("emit_cpp: '" + name + "' is not a C++ identifier");
      if (!names.insert(name).second) throw std::invalid_argument("emit_cpp: series '" + name + "' given twice");
      require_same_symbols(series[0].second, s);
      layouts_.push_back(layout(s));
    }
    offset_.assign(ns_ + 1, 0);
    for (std::size_t i = 0; i < ns_; ++i) offset_[i + 1] = offset_[i] + (hi_[i] - lo_[i] + 1);
    for (std::size_t i = 0; i < series_.size(); ++i) programs_.push_back(program(i));
    make_groups();
  }

  std::vector<EmittedFile> files() const {
    std::vector<EmittedFile> out;
    out.push_back({o_.header, header()});
    out.push_back({"tables_common.cpp", common_tables()});
    // The units: at least o_.units (as many as there are pieces, if fewer), more when the
    // straight-line code exceeds terms_per_unit per unit. Tables and straight-line parts
    // are spread separately, largest first, each to the lightest unit.
    std::size_t terms = 0;
    for (const auto& p : parts_) terms += p.terms;
    std::size_t units = std::max<std::size_t>(1, std::min(o_.units, series_.size() + parts_.size()));
    if (o_.terms_per_unit > 0) units = std::max(units, (terms + o_.terms_per_unit - 1) / o_.terms_per_unit);
    std::vector<std::size_t> sizes;
    for (const auto& p : programs_) sizes.push_back(p.code.size() + 1);
    const auto tables = spread(sizes, units);
    sizes.clear();
    for (const auto& p : parts_) sizes.push_back(p.terms + 1);
    const auto parts = spread(sizes, units);
    for (std::size_t u = 0; u < units; ++u) out.push_back({cat("tables_", u, ".cpp"), unit(tables[u], parts[u])});
    return out;
  }

 private:
  struct Program {
    std::vector<int> code;
    std::vector<std::string> coefficients;
  };

  // The straight-line double code of a group: series evaluated together at one point. Each
  // (series, trigonometric argument) is a block whose coefficient — a function of the
  // symbols only — is computed by the group's parts from the workspace w (the powers of the
  // Horner symbols that the Horner schemes step by and the monomials in the other symbols);
  // the combination with cos and sin of the arguments follows.
  struct Block {
    std::size_t output;  // position in the group
    std::vector<int> multipliers;
    bool is_sin, trivial;
  };
  struct Group {
    std::string name;
    std::vector<std::size_t> members;                 // series indices, in output order
    std::map<std::pair<std::size_t, int>, int> hpow;  // (Horner symbol 0|1, exponent) → w index
    std::map<std::vector<int>, int> monomial;         // non-unit monomial → w index
    int size = 0;                                     // of w
    std::vector<Block> blocks;
    std::vector<std::size_t> parts;  // indices into parts_
  };
  struct Part {
    std::size_t group;
    std::string name;  // function name in namespace parts
    std::string body;
    std::size_t terms = 0;
  };

  Layout layout(const Series& s) {
    Layout l;
    for (const auto& term : s.terms()) {
      TermSpec t = s.unpack(term);
      for (std::size_t i = 0; i < ns_; ++i) {
        lo_[i] = std::min(lo_[i], t.exponents[i]);
        hi_[i] = std::max(hi_[i], t.exponents[i]);
      }
      for (std::size_t j = 0; j < na_; ++j) kmax_[j] = std::max(kmax_[j], std::abs(t.multipliers[j]));
      std::pair<int, int> h{0, 0};
      if (!horner_.empty()) h.first = std::exchange(t.exponents[horner_[0]], 0);
      if (horner_.size() > 1) h.second = std::exchange(t.exponents[horner_[1]], 0);
      const bool trivial = std::all_of(t.multipliers.begin(), t.multipliers.end(), [](int m) { return m == 0; });
      if (!trivial) arguments_.emplace(t.multipliers, arguments_.size());
      monomials_.emplace(t.exponents, monomials_.size());
      l[TrigKey{t.multipliers, t.is_sin}][t.exponents][h] = t.coef;
    }
    return l;
  }

  int power(std::size_t symbol, int e) const { return offset_[symbol] + (e - lo_[symbol]); }

  // The Horner schedule of one series: for each trigonometric argument, g = Σ_m m·h_m with
  // h_m = Σ_a x0^a Q_a(x1) nested over the present degrees, then r += cos|sin(arg)·g.
  Program program(std::size_t index) const {
    Program p;
    std::map<std::string, int> ids;
    auto k = [&](const Rational& q) {
      auto [it, fresh] = ids.emplace(q.to_string(), static_cast<int>(p.coefficients.size()));
      if (fresh) p.coefficients.push_back(q.to_string());
      return it->second;
    };
    auto emit = [&](std::initializer_list<int> ops) { p.code.insert(p.code.end(), ops); };
    const std::size_t x0 = horner_.empty() ? 0 : horner_[0];
    const std::size_t x1 = horner_.size() > 1 ? horner_[1] : 0;
    auto poly1 = [&](const std::map<int, Rational>& q) {
      auto it = q.rbegin();
      emit({q_set, k(it->second)});
      for (auto prev = it++; it != q.rend(); prev = it++) emit({q_muladd, power(x1, prev->first - it->first), k(it->second)});
      if (q.begin()->first != 0) emit({q_mul, power(x1, q.begin()->first)});
    };
    for (const auto& [tk, monos] : layouts_[index]) {
      emit({g_zero});
      for (const auto& [e, poly] : monos) {
        const int m = static_cast<int>(monomials_.at(e));
        if (poly.size() == 1 && poly.begin()->first == std::pair<int, int>{0, 0}) {
          emit({g_add_k, k(poly.begin()->second), m});
          continue;
        }
        std::map<int, std::map<int, Rational>> by_first;
        for (const auto& [d, c] : poly) by_first[d.first][d.second] = c;
        auto it = by_first.rbegin();
        poly1(it->second);
        emit({h_set});
        for (auto prev = it++; it != by_first.rend(); prev = it++) {
          poly1(it->second);
          emit({h_muladd, power(x0, prev->first - it->first)});
        }
        if (by_first.begin()->first != 0) emit({h_mul, power(x0, by_first.begin()->first)});
        emit({g_add_h, m});
      }
      auto arg = arguments_.find(tk.multipliers);
      if (arg == arguments_.end())
        emit({r_add_g});
      else
        emit({tk.is_sin ? r_add_sin : r_add_cos, static_cast<int>(arg->second)});
    }
    return p;
  }

  // ---- The straight-line double code ----

  // Series agreeing up to their last underscore form a group (T1_direct_theta …
  // T1_direct_J → T1_direct, n_theta … n_phi → n), in the order of their first member.
  void make_groups() {
    std::map<std::string, std::size_t> by_name;
    for (std::size_t i = 0; i < series_.size(); ++i) {
      const std::string& name = series_[i].first;
      const auto cut = name.rfind('_');
      const std::string g = cut == std::string::npos || cut == 0 ? name : name.substr(0, cut);
      auto [it, fresh] = by_name.emplace(g, groups_.size());
      if (fresh) groups_.push_back(Group{g, {}, {}, {}, 0, {}, {}});
      groups_[it->second].members.push_back(i);
    }
    std::set<std::string> functions;
    for (const auto& g : groups_)
      for (const char* suffix : {"", "_coefficients", "_combine"})
        if (!functions.insert(g.name + suffix).second)
          throw std::invalid_argument("emit_cpp: the function names of group '" + g.name + "' collide with another group's");
    for (std::size_t g = 0; g < groups_.size(); ++g) make_parts(g);
  }

  // A workspace slot while the parts are written ("w[@i]"), renumbered when the group is
  // complete (remap), and as it is finally written.
  static std::string token(int index) { return cat("w[@", index, "]"); }
  static std::string w(int index) { return cat("w[", index, "]"); }
  template <class Key>
  int slot(std::map<Key, int>& m, const Key& k, int& size, int width = 1) const {
    auto [it, fresh] = m.emplace(k, size);
    if (fresh) size += width;
    return it->second;
  }

  // Σ over degrees of Horner symbol h, nested: ((k_top x^gap + k) x^gap + …) x^low.
  template <class Coefficient>
  Expr nest(const std::map<int, Coefficient>& q, std::size_t h, Group& g, const auto& inner) const {
    auto it = q.rbegin();
    Expr e = inner(it->second);
    for (auto prev = it++; it != q.rend(); prev = it++)
      e = plus(times(e, token(slot(g.hpow, std::pair{h, prev->first - it->first}, g.size))), inner(it->second));
    if (q.begin()->first != 0) e = times(e, token(slot(g.hpow, std::pair{h, q.begin()->first}, g.size)));
    return e;
  }

  // The polynomial in the two Horner symbols in nested Horner form, as the tables'
  // programs compute it. (Choosing per block the outer symbol that needs fewer
  // multiplications saves 10 % of them at order 4 but was no faster: longer outer chains.)
  Expr horner(const HornerPoly& poly, Group& g) const {
    std::map<int, std::map<int, Rational>> by_first;
    for (const auto& [d, c] : poly) by_first[d.first][d.second] = c;
    auto constant = [](const Rational& c) { return Expr{literal(c), 0}; };
    return nest(by_first, 0, g, [&](const std::map<int, Rational>& q) { return nest(q, 1, g, constant); });
  }

  void make_parts(std::size_t gi) {
    Group& g = groups_[gi];
    // The blocks' values are stored at the end of the part: a store into c could alias w,
    // which would make every later term reload its w values.
    std::ostringstream body, stores;
    std::size_t terms = 0;
    auto flush = [&] {
      if (terms == 0) return;
      g.parts.push_back(parts_.size());
      parts_.push_back(Part{gi, cat(g.name, "_part", g.parts.size() - 1), body.str() + stores.str(), terms});
      body.str("");
      stores.str("");
      terms = 0;
    };
    for (std::size_t p = 0; p < g.members.size(); ++p) {
      const std::size_t i = g.members[p];
      for (const auto& [tk, monos] : layouts_[i]) {
        std::size_t block_terms = 0;
        for (const auto& [e, poly] : monos) block_terms += poly.size();
        if (terms > 0 && terms + block_terms > o_.terms_per_part) flush();
        Expr sum{"", 0};
        for (const auto& [e, poly] : monos) {
          const bool unit = std::all_of(e.begin(), e.end(), [](int x) { return x == 0; });
          const Expr h = horner(poly, g);
          Expr term;
          if (unit) term = h;
          else if (h.level == 0) term = times(h, token(slot(g.monomial, e, g.size)));  // k·m, like the tables
          else term = Expr{token(slot(g.monomial, e, g.size)) + " * (" + h.text + ")", 1};
          sum = sum.text.empty() ? term : plus(sum, term);
        }
        const bool trivial = std::all_of(tk.multipliers.begin(), tk.multipliers.end(), [](int m) { return m == 0; });
        body << "  // " << series_[i].first << ": " << argument_text(tk, trivial) << "\n";
        body << "  const double b" << g.blocks.size() << " = " << sum.text << ";\n";
        stores << "  c[" << g.blocks.size() << "] = b" << g.blocks.size() << ";\n";
        g.blocks.push_back(Block{p, tk.multipliers, tk.is_sin, trivial});
        terms += block_terms;
      }
    }
    flush();
    // The workspace in a readable order: Horner powers, then monomials.
    std::vector<int> remap(static_cast<std::size_t>(g.size), 0);
    int next = 0;
    auto renumber = [&](int& index, int width) {
      for (int k = 0; k < width; ++k) remap[static_cast<std::size_t>(index + k)] = next + k;
      index = next;
      next += width;
    };
    for (auto& [k, index] : g.hpow) renumber(index, 1);
    for (auto& [k, index] : g.monomial) renumber(index, 1);
    for (std::size_t pi : g.parts) {
      std::string& b = parts_[pi].body;
      std::string out;
      out.reserve(b.size());
      for (std::size_t at = 0;;) {
        const std::size_t hit = b.find("w[@", at);
        if (hit == std::string::npos) {
          out.append(b, at, std::string::npos);
          break;
        }
        const std::size_t close = b.find(']', hit);
        out.append(b, at, hit - at);
        out += w(remap[static_cast<std::size_t>(std::stoi(b.substr(hit + 3, close - hit - 3)))]);
        at = close + 1;
      }
      b = std::move(out);
    }
  }

  std::string argument_text(const TrigKey& tk, bool trivial) const {
    if (trivial) return "no trigonometric factor";
    std::ostringstream a;
    a << (tk.is_sin ? "sin(" : "cos(");
    bool first = true;
    for (std::size_t j = 0; j < na_; ++j) {
      const int m = tk.multipliers[j];
      if (m == 0) continue;
      if (m < 0) a << (first ? "-" : " - ");
      else if (!first) a << " + ";
      if (std::abs(m) != 1) a << std::abs(m) << " ";
      a << symbols_->angles()[j];
      first = false;
    }
    a << ")";
    return a.str();
  }

  // The group's functions: NAME_coefficients (checks, powers, workspace, parts), NAME_combine
  // (checks, multiples of the angles, cos and sin of the arguments, the sums) and NAME.
  std::string entry(const Group& g) const {
    std::ostringstream c;
    const std::size_t blocks = std::max<std::size_t>(1, g.blocks.size());
    c << "void " << g.name << "_coefficients(const std::array<double, kSymbols>& x, double* c) {\n"
      << "  for (std::size_t i = 0; i < kSymbols; ++i)\n    if (!std::isfinite(x[i])) detail::reject_symbol(i);\n";
    // The exponents each symbol is needed to.
    std::vector<std::set<int>> need(ns_);
    for (const auto& [he, index] : g.hpow) need[horner_[he.first]].insert(he.second);
    for (const auto& [e, index] : g.monomial)
      for (std::size_t i = 0; i < ns_; ++i)
        if (e[i] != 0) need[i].insert(e[i]);
    for (std::size_t i = 0; i < ns_; ++i)
      if (!need[i].empty() && *need[i].begin() < 0)
        c << "  if (x[" << i << "] == 0) detail::reject_zero(" << i << ");\n";
    auto var = [](std::size_t i, int e) { return e < 0 ? cat("p", i, "_m", -e) : cat("p", i, "_", e); };
    for (std::size_t i = 0; i < ns_; ++i) {
      if (need[i].empty()) continue;
      const int lo = *need[i].begin(), hi = *need[i].rbegin();
      c << "  // " << symbols_->symbols()[i] << "\n";
      for (int e = 1; e <= hi; ++e)
        c << "  const double " << var(i, e) << " = " << (e == 1 ? cat("x[", i, "]") : var(i, e - 1) + " * " + cat("x[", i, "]"))
          << ";\n";
      if (lo < 0) c << "  const double " << var(i, -1) << " = 1 / x[" << i << "];\n";
      for (int e = -2; e >= lo; --e) c << "  const double " << var(i, e) << " = " << var(i, e + 1) << " * " << var(i, -1) << ";\n";
    }
    if (!g.parts.empty()) c << "  double w[" << std::max(1, g.size) << "];\n";
    if (!g.parts.empty() && g.size == 0) c << "  w[0] = 0;\n";
    for (const auto& [he, index] : g.hpow)
      c << "  " << w(index) << " = " << var(horner_[he.first], he.second) << ";\n";
    for (const auto& [e, index] : g.monomial) {
      c << "  " << w(index) << " = ";
      bool first = true;
      for (std::size_t i = 0; i < ns_; ++i)
        if (e[i] != 0) {
          c << (first ? "" : " * ") << var(i, e[i]);
          first = false;
        }
      c << ";\n";
    }
    if (g.blocks.empty()) c << "  c[0] = 0;\n";
    for (std::size_t p : g.parts) c << "  parts::" << parts_[p].name << "(w, c);\n";
    c << "}\n\n";

    c << "void " << g.name << "_combine(const double* c, const std::array<double, kAngles>& a, double* out) {\n"
      << "  for (std::size_t j = 0; j < kAngles; ++j)\n    if (!std::isfinite(a[j])) detail::reject_angle(j);\n";
    // cos and sin of the multiples of each angle, by the Chebyshev recurrence.
    std::map<std::vector<int>, std::pair<bool, bool>> used;  // argument → (cos, sin) needed
    for (const auto& b : g.blocks)
      if (!b.trivial) (b.is_sin ? used[b.multipliers].second : used[b.multipliers].first) = true;
    std::vector<int> kmax(na_, 0);
    for (const auto& [m, u] : used)
      for (std::size_t j = 0; j < na_; ++j) kmax[j] = std::max(kmax[j], std::abs(m[j]));
    for (std::size_t j = 0; j < na_; ++j) {
      if (kmax[j] == 0) continue;
      c << "  // multiples of " << symbols_->angles()[j] << "\n";
      if (kmax[j] == 1) {
        // Only what the arguments read (no recurrence reads the other).
        bool need_cos = false, need_sin = false;
        for (const auto& [m, u] : used) {
          if (m[j] == 0) continue;
          const bool alone = std::count(m.begin(), m.end(), 0) + 1 == static_cast<long>(m.size());
          need_cos = need_cos || !alone || u.first;
          need_sin = need_sin || !alone || u.second;
        }
        if (need_cos) c << "  double c" << j << "[2];\n  c" << j << "[1] = std::cos(a[" << j << "]);\n";
        if (need_sin) c << "  double s" << j << "[2];\n  s" << j << "[1] = std::sin(a[" << j << "]);\n";
        continue;
      }
      c << "  double c" << j << "[" << kmax[j] + 1 << "], s" << j << "[" << kmax[j] + 1 << "];\n";
      c << "  c" << j << "[1] = std::cos(a[" << j << "]);\n  s" << j << "[1] = std::sin(a[" << j << "]);\n";
      for (int k = 2; k <= kmax[j]; ++k) {
        const std::string cl = cat("c", j, "[1]");
        if (k == 2) {
          c << "  c" << j << "[2] = 2 * " << cl << " * " << cl << " - 1;\n";
          c << "  s" << j << "[2] = 2 * " << cl << " * s" << j << "[1];\n";
        } else {
          c << "  c" << j << "[" << k << "] = 2 * " << cl << " * c" << j << "[" << k - 1 << "] - c" << j << "[" << k - 2 << "];\n";
          c << "  s" << j << "[" << k << "] = 2 * " << cl << " * s" << j << "[" << k - 1 << "] - s" << j << "[" << k - 2 << "];\n";
        }
      }
    }
    // cos and sin of each argument by the addition formulas, angle by angle, as far as used.
    std::map<std::vector<int>, std::size_t> argument;
    for (const auto& [m, u] : used) {
      std::string cs, sn;
      for (std::size_t j = 0; j < na_; ++j) {
        if (m[j] == 0) continue;
        const std::string cj = cat("c", j, "[", std::abs(m[j]), "]"), sj = cat("s", j, "[", std::abs(m[j]), "]");
        if (cs.empty()) {
          cs = cj;
          sn = m[j] < 0 ? "-" + sj : sj;
          continue;
        }
        // (c, s) ← (c cj ∓ s sj, s cj ± c sj), the lower sign for a negative multiplier.
        auto factor = [](const std::string& e) { return e.find(' ') == std::string::npos ? e : "(" + e + ")"; };
        const char* minus = m[j] > 0 ? " - " : " + ";
        const char* plus = m[j] > 0 ? " + " : " - ";
        std::tie(cs, sn) = std::pair{cat(factor(cs), " * ", cj, minus, factor(sn), " * ", sj),
                                     cat(factor(sn), " * ", cj, plus, factor(cs), " * ", sj)};
      }
      const std::size_t id = argument.size();
      argument.emplace(m, id);
      const TrigKey key{m, false};
      c << "  // " << argument_text(key, false).substr(3) << "\n";
      if (u.first) c << "  const double cos" << id << " = " << cs << ";\n";
      if (u.second) c << "  const double sin" << id << " = " << sn << ";\n";
    }
    // Each output a sum in the order of its blocks; outputs without a term are 0.
    std::vector<std::string> sums(g.members.size());
    for (std::size_t b = 0; b < g.blocks.size(); ++b) {
      const Block& k = g.blocks[b];
      std::string& r = sums[k.output];
      r += cat(r.empty() ? "" : " + ", "c[", b, "]");
      if (!k.trivial) r += cat(" * ", k.is_sin ? "sin" : "cos", argument.at(k.multipliers));
    }
    for (std::size_t p = 0; p < sums.size(); ++p) c << "  out[" << p << "] = " << (sums[p].empty() ? "0" : sums[p]) << ";\n";
    if (g.blocks.empty()) c << "  static_cast<void>(c);\n";
    c << "}\n\n";

    c << "void " << g.name << "(const std::array<double, kSymbols>& x, const std::array<double, kAngles>& a, double* out) {\n"
      << "  double c[" << blocks << "];\n  " << g.name << "_coefficients(x, c);\n  " << g.name << "_combine(c, a, out);\n}\n\n";
    return c.str();
  }

  // Balanced spread of items over units: largest first, each to the lightest unit; each
  // unit's items in their original order.
  static std::vector<std::vector<std::size_t>> spread(const std::vector<std::size_t>& sizes, std::size_t units) {
    std::vector<std::size_t> order(sizes.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return sizes[a] > sizes[b]; });
    std::vector<std::vector<std::size_t>> assigned(units);
    std::vector<std::size_t> load(units, 0);
    for (std::size_t i : order) {
      const std::size_t u = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
      assigned[u].push_back(i);
      load[u] += sizes[i];
    }
    for (auto& a : assigned) std::sort(a.begin(), a.end());
    return assigned;
  }

  std::string prologue() const {
    std::string s = "// Generated by deprit (emit_cpp). Do not edit by hand: regenerate it.\n";
    if (!o_.banner.empty()) s += "// " + o_.banner + "\n";
    return s;
  }

  static void int_array(std::ostringstream& c, const std::vector<int>& v) {
    for (std::size_t i = 0; i < v.size(); ++i) c << (i % 16 == 0 ? "\n    " : " ") << v[i] << ",";
    if (v.empty()) c << "0";
    c << "\n";
  }

  std::string header() const {
    std::ostringstream h;
    h << prologue() << R"(#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

)" << "namespace " << o_.name_space << " {\n\n";
    h << "inline constexpr std::size_t kSymbols = " << ns_ << ", kAngles = " << na_ << ";\n";
    h << "inline constexpr const char* kSymbolNames[kSymbols] = {";
    for (std::size_t i = 0; i < ns_; ++i) h << (i ? ", " : "") << "\"" << symbols_->symbols()[i] << "\"";
    h << "};\ninline constexpr const char* kAngleNames[kAngles] = {";
    for (std::size_t j = 0; j < na_; ++j) h << (j ? ", " : "") << "\"" << symbols_->angles()[j] << "\"";
    h << "};\n";
    std::size_t multiples = 0;
    for (int k : kmax_) multiples += static_cast<std::size_t>(k) + 1;
    h << "inline constexpr std::size_t kPowers = " << offset_[ns_] << ", kMultiples = " << multiples
      << ", kArguments = " << std::max<std::size_t>(1, arguments_.size())
      << ", kMonomials = " << std::max<std::size_t>(1, monomials_.size()) << ";\n\n";
    h << "inline constexpr std::size_t kSeries = " << series_.size() << ";\n"
         "inline constexpr std::array<std::string_view, kSeries> kSeriesNames = {";
    for (std::size_t i = 0; i < series_.size(); ++i) h << (i ? ", " : "") << "\"" << series_[i].first << "\"";
    h << "};\n\ninline std::vector<std::string> series_names() { return {kSeriesNames.begin(), kSeriesNames.end()}; }\n\n";
    h << R"(// ---- Any floating type: Horner programs over tables ----
//
// The tables (tables_*.cpp): power ranges, angle multiples, arguments, monomials, and for
// each series a Horner program over them with its rational coefficients "p" or "p/q".
namespace tables {
enum Op : int { q_set, q_muladd, q_mul, h_set, h_muladd, h_mul, g_zero, g_add_h, g_add_k, r_add_g, r_add_cos, r_add_sin };
struct Program {
  const int* code;
  std::size_t size;
  const char* const* coefficients;
  std::size_t coefficient_count;
};
extern const int kPowerLow[kSymbols];      // lowest exponent of each symbol
extern const int kPowerHigh[kSymbols];     // highest exponent of each symbol
extern const int kMaxMultiple[kAngles];    // highest multiple of each angle
extern const int kArgumentMultipliers[];   // kArguments rows of kAngles multipliers
extern const int kMonomialFactors[];       // kMonomials rows: count, then power-table indices
)";
    for (const auto& [name, s] : series_) h << "extern const Program " << name << ";\n";
    h << "}  // namespace tables\n\n";
    h << R"(// What the series share at one point, computed once: the powers of the symbols, cos and
// sin of the multiples of each angle (Chebyshev recurrence from one cos/sin pair), of each
// trigonometric argument (addition formulas), and the monomials.
template <class T>
class Workspace {
 public:
  // Throws std::domain_error for a non-finite value or a zero raised to a negative power.
  Workspace(const std::array<T, kSymbols>& symbols, const std::array<T, kAngles>& angles) {
    using std::cos;
    using std::isfinite;
    using std::sin;
    std::size_t base = 0;
    for (std::size_t i = 0; i < kSymbols; ++i) {
      const T& x = symbols[i];
      if (!isfinite(x)) throw std::domain_error(std::string(kSymbolNames[i]) + " is not finite");
      const int lo = tables::kPowerLow[i], hi = tables::kPowerHigh[i];
      T* p = power_.data() + base - lo;  // p[e] = x^e
      p[0] = T(1);
      for (int e = 1; e <= hi; ++e) p[e] = p[e - 1] * x;
      if (lo < 0) {
        if (x == T(0)) throw std::domain_error(std::string(kSymbolNames[i]) + " is zero but appears with a negative power");
        const T inverse = T(1) / x;
        for (int e = -1; e >= lo; --e) p[e] = p[e + 1] * inverse;
      }
      base += static_cast<std::size_t>(hi - lo + 1);
    }
    std::array<std::size_t, kAngles> first{};
    std::size_t at = 0;
    for (std::size_t j = 0; j < kAngles; ++j) {
      if (!isfinite(angles[j])) throw std::domain_error(std::string(kAngleNames[j]) + " is not finite");
      first[j] = at;
      T* c = cos_.data() + at;
      T* s = sin_.data() + at;
      c[0] = T(1);
      s[0] = T(0);
      c[1] = cos(angles[j]);
      s[1] = sin(angles[j]);
      for (int k = 1; k < tables::kMaxMultiple[j]; ++k) {
        c[k + 1] = 2 * c[1] * c[k] - c[k - 1];
        s[k + 1] = 2 * c[1] * s[k] - s[k - 1];
      }
      at += static_cast<std::size_t>(tables::kMaxMultiple[j]) + 1;
    }
    for (std::size_t t = 0; t < kArguments; ++t) {
      T c(1), s(0);
      for (std::size_t j = 0; j < kAngles; ++j) {
        const int m = tables::kArgumentMultipliers[t * kAngles + j];
        if (m == 0) continue;
        const std::size_t k = first[j] + static_cast<std::size_t>(m < 0 ? -m : m);
        const T cj = cos_[k], sj = m < 0 ? T(-sin_[k]) : sin_[k];
        const T cn = c * cj - s * sj;
        s = s * cj + c * sj;
        c = cn;
      }
      argument_cos_[t] = c;
      argument_sin_[t] = s;
    }
    for (std::size_t m = 0, i = 0; m < kMonomials; ++m) {
      const int count = tables::kMonomialFactors[i++];
      T v(1);
      for (int f = 0; f < count; ++f) v *= power_[static_cast<std::size_t>(tables::kMonomialFactors[i++])];
      monomial_[m] = v;
    }
  }

  const T& power(std::size_t index) const { return power_[index]; }
  const T& argument_cos(std::size_t t) const { return argument_cos_[t]; }
  const T& argument_sin(std::size_t t) const { return argument_sin_[t]; }
  const T& monomial(std::size_t m) const { return monomial_[m]; }

 private:
  std::array<T, kPowers> power_;
  std::array<T, kMultiples> cos_, sin_;
  std::array<T, kArguments> argument_cos_, argument_sin_;
  std::array<T, kMonomials> monomial_;
};

namespace detail {
template <class T>
T from_text(const std::string& s) {
  if constexpr (std::is_floating_point_v<T>) return static_cast<T>(std::stold(s));
  else return T(s);
}

// The coefficients of a program in T, converted once per type.
template <class T>
std::vector<T> coefficients(const tables::Program& p) {
  std::vector<T> k;
  k.reserve(p.coefficient_count);
  for (std::size_t i = 0; i < p.coefficient_count; ++i) {
    const std::string s = p.coefficients[i];
    const auto slash = s.find('/');
    if (slash == std::string::npos) k.push_back(from_text<T>(s));
    else k.push_back(T(from_text<T>(s.substr(0, slash)) / from_text<T>(s.substr(slash + 1))));
  }
  return k;
}

template <class T>
T run(const tables::Program& p, const std::vector<T>& k, const Workspace<T>& w) {
  T r(0), g(0), h(0), q(0);
  const int* c = p.code;
  const int* end = p.code + p.size;
  auto at = [](int i) { return static_cast<std::size_t>(i); };
  while (c != end) {
    switch (*c++) {
      case tables::q_set: q = k[at(c[0])]; c += 1; break;
      case tables::q_muladd: q = q * w.power(at(c[0])) + k[at(c[1])]; c += 2; break;
      case tables::q_mul: q *= w.power(at(c[0])); c += 1; break;
      case tables::h_set: h = q; break;
      case tables::h_muladd: h = h * w.power(at(c[0])) + q; c += 1; break;
      case tables::h_mul: h *= w.power(at(c[0])); c += 1; break;
      case tables::g_zero: g = T(0); break;
      case tables::g_add_h: g += w.monomial(at(c[0])) * h; c += 1; break;
      case tables::g_add_k: g += k[at(c[0])] * w.monomial(at(c[1])); c += 2; break;
      case tables::r_add_g: r += g; break;
      case tables::r_add_cos: r += w.argument_cos(at(c[0])) * g; c += 1; break;
      case tables::r_add_sin: r += w.argument_sin(at(c[0])) * g; c += 1; break;
      default: throw std::logic_error("corrupt evaluation program");
    }
  }
  return r;
}
}  // namespace detail

)";
    for (const auto& [name, s] : series_)
      h << "template <class T>\nT " << name << "(const Workspace<T>& w) {\n  static const std::vector<T> k = "
        << "detail::coefficients<T>(tables::" << name << ");\n  return detail::run(tables::" << name
        << ", k, w);\n}\n";
    h << "\n// Series number i of kSeriesNames; std::out_of_range for a bad index.\n"
         "template <class T>\nT evaluate_series(std::size_t i, const Workspace<T>& w) {\n  switch (i) {\n";
    for (std::size_t i = 0; i < series_.size(); ++i) h << "    case " << i << ": return " << series_[i].first << "(w);\n";
    h << "  }\n  throw std::out_of_range(\"no series number \" + std::to_string(i));\n}\n\n"
         "// The series by name; std::invalid_argument for an unknown name.\n"
         "template <class T>\nT evaluate_series(std::string_view name, const Workspace<T>& w) {\n"
         "  for (std::size_t i = 0; i < kSeries; ++i)\n    if (kSeriesNames[i] == name) return evaluate_series(i, w);\n"
         "  throw std::invalid_argument(\"unknown series '\" + std::string(name) + \"'\");\n}\n\n";
    // The straight-line double code.
    std::size_t widest = 1, most = 1;
    for (const auto& g : groups_) {
      widest = std::max(widest, g.members.size());
      most = std::max(most, g.blocks.size());
    }
    h << R"(// ---- double: straight-line code ----
//
// The series are grouped by name (all but the last '_'-separated part: T1_direct_ell …
// T1_direct_N form T1_direct), and each group is evaluated at one point in double by one
// function, fast::GROUP(symbols, angles, out), out receiving the group's series in
// kGroupMembers order. It is two steps, also callable apart:
//  * fast::GROUP_coefficients(symbols, c): the coefficient of every trigonometric argument
//    of every series of the group (kGroupCoefficients[g] of them), from the symbols alone —
//    the powers and the monomials computed once, the terms as straight-line code in Horner
//    form in the circle cosines;
//  * fast::GROUP_combine(c, angles, out): cos and sin of the multiples of each angle (one
//    cos/sin pair each, then the Chebyshev recurrence), of the arguments (addition
//    formulas), and the sums, so that a caller whose symbols stay fixed while the angles
//    move computes the coefficients once.
// They throw std::domain_error like Workspace: a non-finite symbol or angle, a zero raised
// to a negative power.
)";
    h << "inline constexpr std::size_t kGroups = " << groups_.size() << ", kMaxGroupSize = " << widest
      << ", kMaxGroupCoefficients = " << most << ";\n";
    h << "inline constexpr std::array<std::string_view, kGroups> kGroupNames = {";
    for (std::size_t g = 0; g < groups_.size(); ++g) h << (g ? ", " : "") << "\"" << groups_[g].name << "\"";
    h << "};\n// Group g's series (numbers into kSeriesNames) are kGroupMembers[kGroupOffsets[g] … kGroupOffsets[g + 1]).\n";
    h << "inline constexpr std::array<std::size_t, kGroups + 1> kGroupOffsets = {";
    std::size_t at = 0;
    for (std::size_t g = 0; g <= groups_.size(); ++g) {
      h << (g ? ", " : "") << at;
      if (g < groups_.size()) at += groups_[g].members.size();
    }
    h << "};\ninline constexpr std::array<std::size_t, kSeries> kGroupMembers = {";
    at = 0;
    for (const auto& g : groups_)
      for (std::size_t i : g.members) h << (at++ ? ", " : "") << i;
    h << "};\ninline constexpr std::array<std::size_t, kGroups> kGroupCoefficients = {";
    for (std::size_t g = 0; g < groups_.size(); ++g) h << (g ? ", " : "") << std::max<std::size_t>(1, groups_[g].blocks.size());
    h << "};\n\nnamespace fast {\n";
    for (const auto& g : groups_)
      h << "void " << g.name << "(const std::array<double, kSymbols>& symbols, const std::array<double, kAngles>& angles, double* out);\n"
        << "void " << g.name << "_coefficients(const std::array<double, kSymbols>& symbols, double* c);\n"
        << "void " << g.name << "_combine(const double* c, const std::array<double, kAngles>& angles, double* out);\n";
    h << "}  // namespace fast\n\n"
         "// Group g by number; std::out_of_range for a bad index.\n"
         "void evaluate_group(std::size_t g, const std::array<double, kSymbols>& symbols, "
         "const std::array<double, kAngles>& angles, double* out);\n"
         "void group_coefficients(std::size_t g, const std::array<double, kSymbols>& symbols, double* c);\n"
         "void combine_group(std::size_t g, const double* c, const std::array<double, kAngles>& angles, double* out);\n"

         "// The series numbers of group g, in the order of its outputs.\n"
         "constexpr std::span<const std::size_t> group_members(std::size_t g) {\n"
         "  return {kGroupMembers.data() + kGroupOffsets[g], kGroupOffsets[g + 1] - kGroupOffsets[g]};\n}\n\n"
         "// The parts of the groups (tables_*.cpp): w is the workspace of GROUP_coefficients, c its\n"
         "// coefficients.\nnamespace parts {\n";
    for (const auto& p : parts_) h << "void " << p.name << "(const double* w, double* c);\n";
    h << "}  // namespace parts\nnamespace detail {\n"
         "[[noreturn]] void reject_symbol(std::size_t i);\n[[noreturn]] void reject_angle(std::size_t j);\n"
         "[[noreturn]] void reject_zero(std::size_t i);\n}  // namespace detail\n\n";
    const std::string ns = o_.name_space + "::";
    h << "// The module as a type, for code generic over emitted modules.\nstruct Module {\n"
         "  template <class T>\n  using workspace = Workspace<T>;\n"
         "  static constexpr std::size_t symbols = kSymbols, angles = kAngles;\n"
         "  static constexpr const std::array<std::string_view, kSeries>& names = kSeriesNames;\n"
         "  template <class T>\n  static T evaluate(std::size_t i, const Workspace<T>& w) { return evaluate_series(i, w); }\n"
         "  // The straight-line double code.\n"
         "  static constexpr std::size_t groups = kGroups, max_group_size = kMaxGroupSize,\n"
         "                               max_coefficients = kMaxGroupCoefficients;\n"
         "  static constexpr std::span<const std::size_t> members(std::size_t g) { return group_members(g); }\n"
         "  static constexpr std::size_t coefficient_count(std::size_t g) { return kGroupCoefficients[g]; }\n"
         "  static void evaluate_group(std::size_t g, const std::array<double, kSymbols>& s, const std::array<double, kAngles>& a,\n"
         "                             double* out) {\n    " << ns << "evaluate_group(g, s, a, out);\n  }\n"
         "  static void coefficients(std::size_t g, const std::array<double, kSymbols>& s, double* c) {\n    "
      << ns << "group_coefficients(g, s, c);\n  }\n"
         "  static void combine(std::size_t g, const double* c, const std::array<double, kAngles>& a, double* out) {\n    "
      << ns << "combine_group(g, c, a, out);\n  }\n"

         "};\n\n}  // namespace "
      << o_.name_space << "\n";
    return h.str();
  }

  std::string common_tables() const {
    std::ostringstream c;
    c << prologue() << "#include \"" << o_.header << "\"\n\nnamespace " << o_.name_space << "::tables {\n\n";
    c << "const int kPowerLow[kSymbols] = {";
    int_array(c, lo_);
    c << "};\nconst int kPowerHigh[kSymbols] = {";
    int_array(c, hi_);
    c << "};\nconst int kMaxMultiple[kAngles] = {";
    int_array(c, kmax_);
    std::vector<int> args(std::max<std::size_t>(1, arguments_.size()) * na_, 0);
    for (const auto& [m, id] : arguments_)
      for (std::size_t j = 0; j < na_; ++j) args[id * na_ + j] = m[j];
    c << "};\nconst int kArgumentMultipliers[] = {";
    int_array(c, args);
    // One factor x_i^e_i per symbol: the power table holds the whole power.
    std::vector<std::vector<int>> rows(std::max<std::size_t>(1, monomials_.size()));
    for (const auto& [e, id] : monomials_)
      for (std::size_t i = 0; i < ns_; ++i)
        if (e[i] != 0) rows[id].push_back(power(i, e[i]));
    std::vector<int> factors;
    for (const auto& r : rows) {
      factors.push_back(static_cast<int>(r.size()));
      factors.insert(factors.end(), r.begin(), r.end());
    }
    c << "};\nconst int kMonomialFactors[] = {";
    int_array(c, factors);
    c << "};\n\n}  // namespace " << o_.name_space << "::tables\n\n";
    // The straight-line entry functions, the dispatch and the errors.
    c << "namespace " << o_.name_space << " {\n\nnamespace detail {\n"
         "void reject_symbol(std::size_t i) { throw std::domain_error(std::string(kSymbolNames[i]) + \" is not finite\"); }\n"
         "void reject_angle(std::size_t j) { throw std::domain_error(std::string(kAngleNames[j]) + \" is not finite\"); }\n"
         "void reject_zero(std::size_t i) {\n  throw std::domain_error(std::string(kSymbolNames[i]) + "
         "\" is zero but appears with a negative power\");\n}\n}  // namespace detail\n\nnamespace fast {\n\n";
    for (const auto& g : groups_)
      c << "// " << g.name << ": " << g.blocks.size() << " coefficients, w holds " << g.size << " values\n" << entry(g);
    c << "}  // namespace fast\n\n";
    auto dispatch = [&](const char* signature, const char* suffix, const char* arguments) {
      c << "void " << signature << " {\n  switch (g) {\n";
      for (std::size_t g = 0; g < groups_.size(); ++g)
        c << "    case " << g << ": return fast::" << groups_[g].name << suffix << "(" << arguments << ");\n";
      c << "  }\n  throw std::out_of_range(\"no group number \" + std::to_string(g));\n}\n\n";
    };
    dispatch("evaluate_group(std::size_t g, const std::array<double, kSymbols>& symbols, const std::array<double, kAngles>& "
             "angles, double* out)",
             "", "symbols, angles, out");
    dispatch("group_coefficients(std::size_t g, const std::array<double, kSymbols>& symbols, double* c)", "_coefficients",
             "symbols, c");
    dispatch("combine_group(std::size_t g, const double* c, const std::array<double, kAngles>& angles, double* out)",
             "_combine", "c, angles, out");

    c << "}  // namespace " << o_.name_space << "\n";
    return c.str();
  }

  std::string unit(const std::vector<std::size_t>& tables, const std::vector<std::size_t>& parts) const {
    std::ostringstream c;
    c << prologue() << "#include \"" << o_.header << "\"\n\nnamespace " << o_.name_space << "::tables {\n\n";
    for (std::size_t i : tables) {
      const auto& name = series_[i].first;
      const Program& p = programs_[i];
      c << "namespace {\nconst int " << name << "_code[] = {";
      int_array(c, p.code);
      c << "};\nconst char* const " << name << "_coefficients[] = {";
      for (std::size_t j = 0; j < p.coefficients.size(); ++j)
        c << (j % 8 == 0 ? "\n    " : " ") << "\"" << p.coefficients[j] << "\",";
      if (p.coefficients.empty()) c << "\"0\"";
      c << "\n};\n}  // namespace\nconst Program " << name << "{" << name << "_code, " << p.code.size() << ", " << name
        << "_coefficients, " << p.coefficients.size() << "};\n\n";
    }
    c << "}  // namespace " << o_.name_space << "::tables\n";
    if (!parts.empty()) {
      c << "\n// Straight-line double code: w is the workspace of the group's GROUP_coefficients\n"
           "// (tables_common.cpp), c its coefficients.\nnamespace "
        << o_.name_space << "::parts {\n\n";
      for (std::size_t p : parts)
        c << "void " << parts_[p].name << "(const double* w, double* c) {\n"
          << (parts_[p].body.find("w[") == std::string::npos ? "  static_cast<void>(w);\n" : "") << parts_[p].body << "}\n\n";
      c << "}  // namespace " << o_.name_space << "::parts\n";
    }
    return c.str();
  }

  const std::vector<std::pair<std::string, Series>>& series_;
  const CppModuleOptions& o_;
  SymbolSetPtr symbols_;
  std::size_t ns_ = 0, na_ = 0;
  std::vector<std::size_t> horner_;
  std::vector<int> lo_, hi_, kmax_, offset_;
  std::map<std::vector<int>, std::size_t> arguments_;
  std::map<std::vector<int>, std::size_t> monomials_;
  std::vector<Layout> layouts_;
  std::vector<Program> programs_;
  std::vector<Group> groups_;
  std::vector<Part> parts_;
};

}  // namespace

std::vector<EmittedFile> emit_cpp(const std::vector<std::pair<std::string, Series>>& series,
                                  const CppModuleOptions& options) {
  return Emitter(series, options).files();
}

}  // namespace deprit
