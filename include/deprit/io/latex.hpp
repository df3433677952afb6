// LaTeX for Poisson series in the form the paper prints, e.g. (3.9)
//     n_ν = −(a₃ − a₁)N − (3κ/2M′)(1 − 3cos²I″)cos J′ + …
// terms gathered by their monomial in the non-circle symbols (ascending in total degree),
// each group's coefficient factored into a rational, powers of cos and sin of the
// inclinations, linear factors in cos² (1 − 3cos²J′)², and a polynomial in cos² — cos rather
// than powers of sin wherever cos² + sin² = 1 allows, 1/sin where it must — and the whole
// broken into lines of bounded width. The symbol and angle names come from the caller, so
// the kernel stays free of any model's notation.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "deprit/kernel/series.hpp"

namespace deprit {

struct LatexNotation {
  std::map<std::string, std::string> names;          // symbols and angles → LaTeX, e.g. "J" → "J'"
  std::map<std::string, std::string> circle_angles;  // cos symbol of a circle pair → its angle, "cE" → "E''"
  std::vector<std::string> factor_order;  // non-circle symbols in printed order; the rest follow in set order
  double line_width = 80;  // in the width of a digit, roughly; the first line also holds the left side
};

// The lines of the paper-like form, to be joined by a line break and an alignment point.
std::vector<std::string> to_latex_lines(const Series& f, const LatexNotation& notation, double first_line_offset = 0);

// An align* environment: lhs &= …, continuation lines indented; breaks between pages allowed.
std::string latex_equation(const std::string& lhs, const Series& f, const LatexNotation& notation);

// Rough printed width of a LaTeX math string, in digit widths (for line breaking).
double latex_width(const std::string& tex);

// Names are data, never markup: a symbol, angle or series name that the notation does not
// map is printed through these, so that no name can run a LaTeX command (\input{…}) or
// unbalance the braces. Text mode (inside \text{…}): the ten special characters as their
// escapes, control characters as spaces. Math mode: letters and digits as they are, '_'
// as \_, anything else in a \text{…}.
std::string latex_escape_text(std::string_view text);
std::string latex_escape_math(std::string_view name);

}  // namespace deprit
