#include "deprit/io/latex.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <vector>

#include "circle_polynomial.hpp"

namespace deprit {

namespace {

using latex_detail::CircleMonomial;
using latex_detail::CirclePolynomial;
using latex_detail::FactoredPolynomial;
using latex_detail::LinearFactor;
using latex_detail::rational_gcd;

struct Token {
  std::string text;
  bool break_before;
};

void append(std::vector<Token>& to, std::vector<Token> more) {
  for (auto& t : more) to.push_back(std::move(t));
}

struct TrigArgument {
  std::vector<int> multipliers;
  bool is_sin;
  friend bool operator==(const TrigArgument&, const TrigArgument&) = default;
};

struct Part {
  TrigArgument argument;
  CirclePolynomial poly;
  FactoredPolynomial factored;
};

// Terms sharing one monomial in the non-circle symbols.
struct Group {
  std::vector<int> powers;  // by symbol index; 0 for the circle symbols
  std::vector<Part> parts;  // by trigonometric argument, in the series' order
  FactoredPolynomial common;  // what all parts share (rest unused)
};

Rational abs(const Rational& q) { return q.sign() < 0 ? -q : q; }

class Printer {
 public:
  Printer(const Series& f, const LatexNotation& notation) : f_(f), n_(notation), syms_(*f.symbols()) {
    circle_of_.assign(syms_.symbols().size(), -1);
    for (std::size_t k = 0; k < syms_.circle_pairs().size(); ++k) {
      circle_of_[syms_.circle_pairs()[k].cos_index] = static_cast<int>(2 * k);
      circle_of_[syms_.circle_pairs()[k].sin_index] = static_cast<int>(2 * k + 1);
    }
    circles_ = syms_.circle_pairs().size();
    for (const auto& name : n_.factor_order)
      if (auto i = syms_.find_symbol(name); i && circle_of_[*i] < 0) order_.push_back(*i);
    for (std::size_t i = 0; i < syms_.symbols().size(); ++i)
      if (circle_of_[i] < 0 && std::find(order_.begin(), order_.end(), i) == order_.end()) order_.push_back(i);
  }

  std::vector<Token> tokens() {
    std::vector<Group> groups = gather();
    // Series-wide common factor: a rational and the powers every group shares.
    std::vector<Rational> contents;
    for (const auto& g : groups) contents.push_back(g.common.content);
    Rational C = groups.size() > 1 ? rational_gcd(contents) : Rational(1);
    if (groups.size() > 1 && groups.front().common.content.sign() < 0) C = -C;
    std::vector<int> Cpowers(syms_.symbols().size(), 0);
    if (groups.size() > 1)
      for (std::size_t i : order_) {
        int lo = groups[0].powers[i], hi = lo;
        for (const auto& g : groups) lo = std::min(lo, g.powers[i]), hi = std::max(hi, g.powers[i]);
        Cpowers[i] = lo > 0 ? lo : hi < 0 ? hi : 0;
      }
    // A bare common denominator (1/64 in (3.9)) stays with the terms, as the paper prints them.
    if (std::all_of(Cpowers.begin(), Cpowers.end(), [](int e) { return e == 0; }))
      C = Rational(C.numerator());
    const bool common_powers = std::any_of(Cpowers.begin(), Cpowers.end(), [](int e) { return e != 0; });
    if (!common_powers && abs(C).is_one()) C = Rational(1);  // a sign alone is not pulled out
    std::vector<Token> out;
    bool first = true;
    for (auto& g : groups) {
      g.common.content /= C;
      for (std::size_t i = 0; i < g.powers.size(); ++i) g.powers[i] -= Cpowers[i];
      std::vector<Token> t = group_tokens(g);
      t.front().text = sign_text(g.common.content.sign() < 0, first) + t.front().text;
      t.front().break_before = !first;
      first = false;
      append(out, std::move(t));
    }
    const bool has_common = !C.is_one() || common_powers;
    if (has_common) {
      std::string prefix = C.sign() < 0 ? "-" : "";  // appended: GCC 12 misreports -Wrestrict on a + chain
      prefix.append(fraction(abs(C), Cpowers, CircleMonomial(2 * circles_, 0)));
      out.front().text = prefix + " \\Bigl\\{" + out.front().text;
      out.back().text += "\\Bigr\\}";
    }
    return out;
  }

 private:
  std::vector<Group> gather() const {
    std::vector<Group> groups;
    std::map<std::vector<int>, std::size_t> index;
    for (const auto& term : f_.terms()) {
      TermSpec t = f_.unpack(term);
      std::vector<int> powers(syms_.symbols().size(), 0);
      CircleMonomial cm(2 * circles_, 0);
      for (std::size_t i = 0; i < t.exponents.size(); ++i) {
        if (circle_of_[i] >= 0)
          cm[static_cast<std::size_t>(circle_of_[i])] = t.exponents[i];
        else
          powers[i] = t.exponents[i];
      }
      t.multipliers.resize(syms_.angles().size(), 0);
      const TrigArgument arg{t.multipliers, t.is_sin};
      auto [it, inserted] = index.emplace(powers, groups.size());
      if (inserted) groups.push_back(Group{powers, {}, {}});
      Group& g = groups[it->second];
      auto part = std::find_if(g.parts.begin(), g.parts.end(), [&](const Part& p) { return p.argument == arg; });
      if (part == g.parts.end()) {
        g.parts.push_back(Part{arg, {}, {}});
        part = g.parts.end() - 1;
      }
      part->poly.emplace(cm, t.coef);
    }
    // Ascending total degree in the non-circle symbols: (3.9) prints a₁M′, κ/M′, κ²/(M′²n), …
    std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
      auto degree = [](const Group& g) {
        int d = 0;
        for (int e : g.powers) d += std::abs(e);
        return d;
      };
      return degree(a) != degree(b) ? degree(a) < degree(b) : a.powers > b.powers;
    });
    for (auto& g : groups) {
      for (auto& p : g.parts) p.factored = latex_detail::factor(p.poly, circles_);
      share_common_factors(g);
    }
    return groups;
  }

  // Moves what every part has in common (content, cos/sin powers, linear factors) to the group.
  void share_common_factors(Group& g) const {
    FactoredPolynomial& c = g.common;
    std::vector<Rational> contents;
    for (const auto& p : g.parts) contents.push_back(p.factored.content);
    c.content = rational_gcd(contents);
    if (g.parts.front().factored.content.sign() < 0) c.content = -c.content;
    c.monomial = g.parts.front().factored.monomial;
    for (const auto& p : g.parts)
      for (std::size_t i = 0; i < c.monomial.size(); ++i) c.monomial[i] = std::min(c.monomial[i], p.factored.monomial[i]);
    for (const auto& lf : g.parts.front().factored.factors) {
      int power = lf.power;
      for (const auto& p : g.parts) {
        auto it = std::find_if(p.factored.factors.begin(), p.factored.factors.end(),
                               [&](const LinearFactor& o) { return o.same_base(lf); });
        power = std::min(power, it == p.factored.factors.end() ? 0 : it->power);
      }
      if (power > 0) c.factors.push_back(LinearFactor{lf.circle, lf.degree, lf.a, lf.b, power});
    }
    for (auto& p : g.parts) {
      p.factored.content /= c.content;
      for (std::size_t i = 0; i < c.monomial.size(); ++i) p.factored.monomial[i] -= c.monomial[i];
      for (const auto& lf : c.factors) {
        auto it = std::find_if(p.factored.factors.begin(), p.factored.factors.end(),
                               [&](const LinearFactor& o) { return o.same_base(lf); });
        it->power -= lf.power;
        if (it->power == 0) p.factored.factors.erase(it);
      }
    }
  }

  std::string name(const std::string& s) const {
    auto it = n_.names.find(s);
    return it == n_.names.end() ? latex_escape_math(s) : it->second;
  }

  static std::string power(const std::string& base, int e) {
    if (e == 1) return base;
    const bool brace = base.find('\'') != std::string::npos || base.find(' ') != std::string::npos ||
                       base.find("\\_") != std::string::npos || base.find("\\text") != std::string::npos;
    return (brace ? "{" + base + "}" : base) + "^{" + std::to_string(e) + "}";
  }

  std::string circle_angle(std::size_t k) const {
    const std::string& cos_name = syms_.symbols()[syms_.circle_pairs()[k].cos_index];
    auto it = n_.circle_angles.find(cos_name);
    return it == n_.circle_angles.end() ? latex_escape_math(cos_name) : it->second;
  }

  // \cos^{e} I'' or \sin^{e} J'.
  std::string circle_power(std::size_t slot, int e) const {
    const std::string fn = slot % 2 == 0 ? "\\cos" : "\\sin";
    return fn + (e == 1 ? "" : "^{" + std::to_string(e) + "}") + " " + circle_angle(slot / 2);
  }

  static std::string join(const std::vector<std::string>& parts) {
    std::string s;
    for (const auto& p : parts) s += (s.empty() ? "" : " ") + p;
    return s;
  }

  // |q| · Π symbols^powers as a fraction where there is a denominator, then the positive
  // powers of the circle functions (negative ones go below): −(9κ²/16M′²n) cos I″ sin²I″ (3.7).
  // "1" when there is nothing.
  std::string fraction(const Rational& q, const std::vector<int>& powers, const CircleMonomial& cm) const {
    std::vector<std::string> num, den, after;
    for (std::size_t i : order_) {
      if (powers[i] > 0) num.push_back(power(name(syms_.symbols()[i]), powers[i]));
      if (powers[i] < 0) den.push_back(power(name(syms_.symbols()[i]), -powers[i]));
    }
    for (std::size_t slot = 0; slot < cm.size(); ++slot) {
      if (cm[slot] > 0) after.push_back(circle_power(slot, cm[slot]));
      if (cm[slot] < 0) den.push_back(circle_power(slot, -cm[slot]));
    }
    const std::string qn = q.numerator().get_str(), qd = q.denominator().get_str();
    if (qd != "1") den.insert(den.begin(), qd);
    if (qn != "1" || (num.empty() && (!den.empty() || after.empty()))) num.insert(num.begin(), qn);
    std::string s = den.empty() ? join(num) : "\\frac{" + join(num) + "}{" + join(den) + "}";
    if (s == "1" && !after.empty()) s.clear();
    for (const auto& a : after) s += (s.empty() ? "" : " ") + a;
    return s;
  }

  std::string linear_factor(const LinearFactor& lf) const {
    const long b = std::labs(lf.b);
    std::string s = "\\bigl(" + std::to_string(lf.a) + (lf.b < 0 ? " - " : " + ") + (b == 1 ? "" : std::to_string(b)) +
                    circle_power(2 * lf.circle, lf.degree) + "\\bigr)";
    return lf.power == 1 ? s : s + "^{" + std::to_string(lf.power) + "}";
  }

  std::string factors_text(const std::vector<LinearFactor>& factors) const {
    std::vector<std::string> s;
    for (const auto& lf : factors) s.push_back(linear_factor(lf));
    return join(s);
  }

  std::string trig_text(const TrigArgument& arg) const {
    std::string s;
    int count = 0;
    for (std::size_t a = 0; a < arg.multipliers.size(); ++a) {
      int m = arg.multipliers[a];
      if (m == 0) continue;
      ++count;
      s += s.empty() ? (m < 0 ? "-" : "") : (m < 0 ? " - " : " + ");
      m = std::abs(m);
      s += (m == 1 ? "" : std::to_string(m)) + name(syms_.angles()[a]);
    }
    if (count == 0) return "";
    const std::string fn = arg.is_sin ? "\\sin" : "\\cos";
    return count == 1 ? fn + " " + s : fn + "(" + s + ")";
  }

  static std::string sign_text(bool negative, bool first) {
    if (first) return negative ? "-" : "";
    return negative ? "- " : "+ ";
  }

  // The remaining polynomial: in the first circle's cosine (outer), its coefficients
  // polynomials in the others, ascending, as (3.9) prints them.
  std::vector<Token> polynomial_tokens(const CirclePolynomial& p) const {
    std::vector<Token> out;
    auto outer_of = [](const CircleMonomial& m) { return CircleMonomial(m.begin(), m.begin() + 2); };
    auto it = p.begin();
    bool first = true;
    while (it != p.end()) {
      const CircleMonomial outer = outer_of(it->first);
      auto end = it;
      while (end != p.end() && outer_of(end->first) == outer) ++end;
      CircleMonomial outer_full(2 * circles_, 0);
      outer_full[0] = outer[0], outer_full[1] = outer[1];
      const std::string outer_text = monomial_text(outer_full);
      const bool single = std::next(it) == end;
      if (single || outer_text.empty()) {
        for (; it != end; ++it) {
          out.push_back(Token{sign_text(it->second.sign() < 0, first) + term_text(abs(it->second), it->first), !first});
          first = false;
        }
      } else {
        const bool negative = it->second.sign() < 0;  // pull the sign of the first coefficient out
        bool first_inner = true;
        for (; it != end; ++it) {
          CircleMonomial inner = it->first;
          inner[0] = inner[1] = 0;
          const bool neg = (it->second.sign() < 0) != negative;
          std::string t = first_inner ? sign_text(negative, first) + "\\bigl(" : "";
          t += sign_text(neg, first_inner) + term_text(abs(it->second), inner);
          out.push_back(Token{t, !first || !first_inner});
          first_inner = false;
        }
        out.back().text += "\\bigr) " + outer_text;
        first = false;
      }
    }
    return out;
  }

  std::string monomial_text(const CircleMonomial& m) const {
    std::vector<std::string> s;
    for (std::size_t slot = 2; slot < m.size(); ++slot)  // inner circles first, as (3.9)
      if (m[slot] != 0) s.push_back(circle_power(slot, m[slot]));
    for (std::size_t slot = 0; slot < 2 && slot < m.size(); ++slot)
      if (m[slot] != 0) s.push_back(circle_power(slot, m[slot]));
    return join(s);
  }

  std::string term_text(const Rational& q, const CircleMonomial& m) const {
    const std::string mono = monomial_text(m);
    if (mono.empty()) return q.to_string();
    return q.is_one() ? mono : q.to_string() + mono;
  }

  // One trigonometric argument's coefficient and the argument; the sign is the caller's.
  // A polynomial with nothing before or after it needs no bracket when it stands alone.
  std::vector<Token> part_tokens(const Part& p, bool standalone) const {
    const FactoredPolynomial& f = p.factored;
    std::string prefix = fraction(abs(f.content), std::vector<int>(syms_.symbols().size(), 0), f.monomial);
    if (prefix == "1") prefix.clear();
    const std::string factors = factors_text(f.factors);
    if (!factors.empty()) prefix += (prefix.empty() ? "" : " ") + factors;
    const std::string trig = trig_text(p.argument);
    const bool rest_is_one = f.rest.size() == 1 && f.rest.begin()->second.is_one() &&
                             std::all_of(f.rest.begin()->first.begin(), f.rest.begin()->first.end(), [](int e) { return e == 0; });
    if (rest_is_one) {
      std::string t = prefix;
      if (!trig.empty()) t += (t.empty() ? "" : " ") + trig;
      return {Token{t.empty() ? "1" : t, false}};
    }
    std::vector<Token> poly = polynomial_tokens(f.rest);
    if (prefix.empty() && trig.empty() && standalone) return poly;
    poly.front().text = prefix + (prefix.empty() ? "" : " ") + "\\bigl[" + poly.front().text;
    poly.back().text += "\\bigr]" + (trig.empty() ? "" : " " + trig);
    return poly;
  }

  std::vector<Token> group_tokens(const Group& g) const {
    std::string prefix = fraction(abs(g.common.content), g.powers, g.common.monomial);
    const std::string factors = factors_text(g.common.factors);
    if (!factors.empty()) prefix = (prefix == "1" ? "" : prefix + " ") + factors;
    std::vector<Token> out;
    if (g.parts.size() == 1) {
      std::vector<Token> t = part_tokens(g.parts.front(), prefix == "1");
      if (prefix != "1") t.front().text = t.front().text == "1" ? prefix : prefix + " " + t.front().text;
      return t;
    }
    bool first = true;
    for (const auto& p : g.parts) {
      std::vector<Token> t = part_tokens(p, true);
      t.front().text = sign_text(p.factored.content.sign() < 0, first) + t.front().text;
      t.front().break_before = !first;
      first = false;
      append(out, std::move(t));
    }
    if (prefix != "1") {
      out.front().text = prefix + " \\Bigl[" + out.front().text;
      out.back().text += "\\Bigr]";
    }
    return out;
  }

  const Series& f_;
  const LatexNotation& n_;
  const SymbolSet& syms_;
  std::vector<int> circle_of_;  // symbol index → slot in a CircleMonomial, or −1
  std::size_t circles_ = 0;
  std::vector<std::size_t> order_;  // non-circle symbols in printed order
};

}  // namespace

double latex_width(const std::string& tex) {
  double w = 0;
  for (std::size_t i = 0; i < tex.size();) {
    const char ch = tex[i];
    if (ch == '\\') {
      std::size_t j = i + 1;
      while (j < tex.size() && std::isalpha(static_cast<unsigned char>(tex[j]))) ++j;
      const std::string cmd = tex.substr(i + 1, j - i - 1);
      if (cmd.empty()) {  // \{ \} \, …
        w += 1;
        i = j + 1;
        continue;
      }
      if (cmd == "frac") {
        // \frac{a}{b}: as wide as the wider of a and b.
        // Unbalanced braces (foreign input) end the group at the end of the text.
        auto group = [&](std::size_t& k) {
          int depth = 0;
          const std::size_t start = k;
          for (; k < tex.size(); ++k) {
            if (tex[k] == '{') ++depth;
            if (tex[k] == '}' && --depth == 0) break;
          }
          const std::size_t end = std::min(k, tex.size());
          ++k;
          return end > start + 1 ? tex.substr(start + 1, end - start - 1) : std::string();
        };
        std::size_t k = j;
        const std::string a = group(k), b = group(k);
        w += std::max(latex_width(a), latex_width(b)) + 0.5;
        i = k;
        continue;
      }
      if (cmd == "cos" || cmd == "sin") w += 2.6;
      else if (cmd == "quad") w += 2;
      else if (cmd != "bigl" && cmd != "bigr" && cmd != "Bigl" && cmd != "Bigr" && cmd != "left" && cmd != "right") w += 1.1;
      i = j;
      continue;
    }
    if (ch == '^' || ch == '_') {
      std::size_t j = i + 1;
      std::string script;
      if (j < tex.size() && tex[j] == '{') {
        int depth = 0;
        const std::size_t start = j;
        for (; j < tex.size(); ++j) {
          if (tex[j] == '{') ++depth;
          if (tex[j] == '}' && --depth == 0) break;
        }
        script = tex.substr(start + 1, j - start - 1);
        ++j;
      } else if (j < tex.size()) {
        script = tex.substr(j, 1);
        ++j;
      }
      w += 0.7 * latex_width(script);
      i = j;
      continue;
    }
    if (ch == '+' || ch == '-' || ch == '=') w += 1.8;
    else if (ch == '\'') w += 0.3;
    else if (ch != '{' && ch != '}' && ch != ' ' && ch != '&') w += 1;
    ++i;
  }
  return w;
}

std::string latex_escape_text(std::string_view text) {
  std::string out;
  for (const char ch : text) {
    switch (ch) {
      case '\\': out += "\\textbackslash{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '~': out += "\\textasciitilde{}"; break;
      case '{': case '}': case '$': case '&': case '#': case '_': case '%':
        out += '\\';
        out += ch;
        break;
      default:
        out += static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F ? ' ' : ch;
    }
  }
  return out;
}

std::string latex_escape_math(std::string_view name) {
  std::string out;
  for (std::size_t i = 0; i < name.size();) {
    const char ch = name[i];
    if (std::isalnum(static_cast<unsigned char>(ch))) {
      out += ch;
      ++i;
    } else if (ch == '_') {
      out += "\\_";
      ++i;
    } else {
      std::size_t j = i;
      while (j < name.size() && !std::isalnum(static_cast<unsigned char>(name[j])) && name[j] != '_') ++j;
      out += "\\text{" + latex_escape_text(name.substr(i, j - i)) + "}";
      i = j;
    }
  }
  return out;
}

namespace {
// Bracket depth at the start of each token, from the sized delimiters \bigl … \Bigr.
std::vector<int> depths(const std::vector<Token>& tokens) {
  std::vector<int> out;
  int depth = 0;
  for (const auto& t : tokens) {
    out.push_back(depth);
    for (std::size_t i = 0; (i = t.text.find('\\', i)) != std::string::npos; ++i) {
      const std::string_view rest = std::string_view(t.text).substr(i + 1, 4);
      if (rest == "bigl" || rest == "Bigl") ++depth;
      if (rest == "bigr" || rest == "Bigr") --depth;
    }
  }
  return out;
}
}  // namespace

std::vector<std::string> to_latex_lines(const Series& f, const LatexNotation& notation, double first_line_offset) {
  if (f.is_zero()) return {"0"};
  const std::vector<Token> tokens = Printer(f, notation).tokens();
  const std::vector<int> depth = depths(tokens);
  std::vector<double> width;
  for (const auto& t : tokens) width.push_back(latex_width(t.text) + 1);
  // Greedy, but a line that overflows is cut at the shallowest break point of its second
  // half, so that lines end between whole terms rather than inside a bracket.
  std::vector<std::string> lines;
  std::size_t start = 0;
  double indent = first_line_offset;
  while (start < tokens.size()) {
    double used = indent;
    std::size_t end = start;
    while (end < tokens.size() && (end == start || used + width[end] <= notation.line_width || !tokens[end].break_before)) {
      used += width[end];
      ++end;
    }
    if (end < tokens.size()) {
      std::size_t best = end;
      double w = indent;
      for (std::size_t j = start; j < end; ++j) {
        if (j > start && tokens[j].break_before && w >= indent + 0.5 * (notation.line_width - indent) &&
            depth[j] < depth[best])
          best = j;
        w += width[j];
      }
      end = best;
    }
    std::string line;
    for (std::size_t j = start; j < end; ++j) line += (line.empty() ? "" : " ") + tokens[j].text;
    lines.push_back(line);
    start = end;
    indent = 3;  // the continuation indent
  }
  return lines;
}

std::string latex_equation(const std::string& lhs, const Series& f, const LatexNotation& notation) {
  const auto lines = to_latex_lines(f, notation, latex_width(lhs) + 2);
  std::string out = "\\begin{align*}\n  " + lhs + " &= " + lines.front();
  for (std::size_t i = 1; i < lines.size(); ++i) out += " \\\\\n  &\\quad " + lines[i];
  return out + "\n\\end{align*}\n";
}

}  // namespace deprit
