// The paper-like LaTeX printer on hand-built series, against hand-typed strings, and read
// back as numbers.
#include <gtest/gtest.h>

#include "deprit/io/latex.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/io/json.hpp"
#include "deprit/model/theory_document.hpp"
#include "latex_evaluator.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;

TEST(Latex, GroupsByMonomialAndUsesTheNames) {
  const auto s = attitude::symbol_set();
  const int two_ell_minus_mu[] = {2, -1, 0};
  const Series kappa = Series::symbol(s, "kappa"), cJ = Series::symbol(s, "cJ"), M = Series::symbol(s, "M", -1);
  // 3/4 κ cos²J M⁻¹ cos(2ℓ − μ) − κ sin(2ℓ − μ) + 1/2: ascending degree in κ, M.
  const Series f = Rational(3, 4) * kappa * cJ * cJ * M * Series::cosine(s, two_ell_minus_mu) -
                   kappa * Series::sine(s, two_ell_minus_mu) + Series::constant(s, Rational(1, 2));
  EXPECT_EQ(to_latex_lines(f, attitude::latex_notation(0)),
            std::vector<std::string>{"\\frac{1}{2} - \\kappa \\sin(2\\ell - \\mu) + \\frac{3 \\kappa}{4 M} \\cos^{2} J "
                                     "\\cos(2\\ell - \\mu)"});
  EXPECT_EQ(to_latex_lines(Series(s), attitude::latex_notation(0)), std::vector<std::string>{"0"});
  EXPECT_EQ(to_latex_lines(Series::symbol(s, "a1", 2), LatexNotation{}), std::vector<std::string>{"a1^{2}"});  // no names
}

TEST(LatexNames, EscapesInTextAndMath) {
  EXPECT_EQ(latex_escape_text("a_b {c} $&#% ^~ \\input\n"),
            "a\\_b \\{c\\} \\$\\&\\#\\% \\textasciicircum{}\\textasciitilde{} \\textbackslash{}input ");
  EXPECT_EQ(latex_escape_math("a1"), "a1");
  EXPECT_EQ(latex_escape_math("a_1"), "a\\_1");
  EXPECT_EQ(latex_escape_math("\\input{/etc/hostname}"), "\\text{\\textbackslash{}}input\\text{\\{/}etc\\text{/}hostname\\text{\\}}");
}

// A name the notation does not map is printed escaped: it can neither run a command nor
// unbalance the braces (which made latex_width read past the end).
TEST(LatexNames, NamesAreDataNeverMarkup) {
  const auto s = SymbolSet::make({"\\input{/etc/hostname}", "a{b", "c_d"}, {"}q"});
  const int one[] = {1};
  const Series f = Series::symbol(s, "\\input{/etc/hostname}", 2) * Series::symbol(s, "a{b", -1) *
                       Series::cosine(s, one) +
                   Series::symbol(s, "c_d", 3);
  const auto lines = to_latex_lines(f, LatexNotation{});
  std::string text;
  for (const auto& l : lines) text += l;
  EXPECT_EQ(text.find("\\input{"), std::string::npos) << text;
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\') {
      ++i;  // \{ and \} are characters, not groups
    } else if (text[i] == '{') {
      ++depth;
    } else if (text[i] == '}') {
      EXPECT_GE(--depth, 0) << text;
    }
  }
  EXPECT_EQ(depth, 0) << text;
  EXPECT_NE(text.find("{c\\_d}^{3}"), std::string::npos) << text;
  EXPECT_NO_THROW(latex_width("\\frac{a{b}{c"));
  EXPECT_NO_THROW(latex_width("\\frac"));
  EXPECT_NO_THROW(latex_width("x^{"));
}

}  // namespace

namespace {
using namespace deprit;

Series sym(const char* name, int e = 1) { return Series::symbol(attitude::symbol_set(), name, e); }

// K_{0,2} of (3.5), typed from the paper: 2! κ/4 (1 − 3cos²J′)(1 − 3cos²I′ − 3 sin²I′ cos 2ℓ′).
TEST(LatexPaperForm, KZeroTwoAsThePaperPrintsIt) {
  const auto s = attitude::symbol_set();
  const int two_ell[] = {2, 0, 0};
  const Series one = Series::constant(s, 1);
  const Series cJ = sym("cJ"), cI = sym("cI"), sI = sym("sI");
  const Series K02 = Rational(2, 4) * sym("kappa") * (one - 3 * cJ * cJ) *
                     (one - 3 * cI * cI - 3 * sI * sI * Series::cosine(s, two_ell));
  EXPECT_EQ(to_latex_lines(K02, attitude::latex_notation(1)),
            std::vector<std::string>{"\\frac{\\kappa}{2} \\bigl(1 - 3\\cos^{2} J'\\bigr) \\Bigl[\\bigl(1 - 3\\cos^{2} I'\\bigr) "
                                     "- 3 \\sin^{2} I' \\cos 2\\ell'\\Bigr]"});
}

// K₃ of (3.7): −3! 9κ²/(16M′n) cos I″ sin²I″ (1 − 3cos²J′)².
TEST(LatexPaperForm, KThreeWithFactorsAndPrimes) {
  const auto s = attitude::symbol_set();
  const Series one = Series::constant(s, 1);
  const Series cJ = sym("cJ"), cI = sym("cI"), sI = sym("sI");
  const Series f = one - 3 * cJ * cJ;
  const Series K3 = Rational(-6 * 9, 16) * sym("kappa", 2) * sym("M", -1) * sym("n", -1) * cI * sI * sI * f * f;
  EXPECT_EQ(to_latex_lines(K3, attitude::latex_notation(2)),
            std::vector<std::string>{
                "-\\frac{27 \\kappa^{2}}{8 n M'} \\cos I'' \\sin^{2} I'' \\bigl(1 - 3\\cos^{2} J'\\bigr)^{2}"});
}

// The 1/sin J of the transformation equations goes below the fraction bar; a bare sign or
// denominator common to all groups stays with the terms, as in (3.9).
TEST(LatexPaperForm, NegativeSinePowersAndCommonFactors) {
  const auto s = attitude::symbol_set();
  const int mu[] = {0, 1, 0};
  const Series f = Rational(3, 2) * sym("kappa") * sym("M", -2) * sym("cJ") * sym("sJ", -1) * Series::sine(s, mu);
  EXPECT_EQ(to_latex_lines(f, attitude::latex_notation(0)),
            std::vector<std::string>{"\\frac{3 \\kappa}{2 M^{2} \\sin J} \\cos J \\sin \\mu"});
  const Series g = -sym("n") - Rational(3, 2) * sym("kappa") * sym("M", -1) * sym("cI");
  EXPECT_EQ(to_latex_lines(g, attitude::latex_notation(2)),
            std::vector<std::string>{"-n - \\frac{3 \\kappa}{2 M'} \\cos I''"});
  const Series h = Rational(2, 3) * sym("a1") * sym("M", 2) + Rational(4, 3) * sym("a3") * sym("M", 2) * sym("cJ", 2);
  EXPECT_EQ(to_latex_lines(h, attitude::latex_notation(0)),
            std::vector<std::string>{"\\frac{2 M^{2}}{3} \\Bigl\\{a_1 + 2 a_3 \\cos^{2} J\\Bigr\\}"});
}

// Breaking into lines changes nothing but the breaks, and keeps lines within the width.
TEST(LatexPaperForm, LineBreakingProperty) {
  deprit::testing::RandomSeries random(7);
  deprit::testing::RandomSeriesOptions o;
  o.terms = 40;
  for (int trial = 0; trial < 30; ++trial) {
    const Series f = random(o);
    if (f.is_zero()) continue;
    LatexNotation narrow = attitude::latex_notation(1), wide = narrow;
    narrow.line_width = 60;
    wide.line_width = 1e9;
    const auto lines = to_latex_lines(f, narrow);
    const auto one = to_latex_lines(f, wide);
    ASSERT_EQ(one.size(), 1u);
    std::string joined;
    for (const auto& l : lines) joined += (joined.empty() ? "" : " ") + l;
    EXPECT_EQ(joined, one.front());
    for (std::size_t i = 1; i + 1 < lines.size(); ++i) EXPECT_LE(latex_width(lines[i]), 60 + 30) << lines[i];
  }
}

TEST(LatexPaperForm, WidthEstimate) {
  EXPECT_DOUBLE_EQ(latex_width("ab"), 2);
  EXPECT_DOUBLE_EQ(latex_width("\\frac{abc}{d}"), 3.5);
  EXPECT_LT(latex_width("\\cos^{2} J"), latex_width("\\cos J") + 1);
}

}  // namespace

namespace {
using namespace deprit;

// The paper-like form read back as numbers equals the series at random points, for random
// series and for the whole checked-in order-4 theory.
void expect_reads_back(const Series& f, int stage, deprit::testing::RandomSeries& random, const std::string& what) {
  const LatexNotation notation = attitude::latex_notation(stage);
  const auto& syms = *f.symbols();
  for (int k = 0; k < 3; ++k) {
    const deprit::testing::Point p = deprit::testing::random_point(random);
    std::map<std::string, double> values;
    for (std::size_t i = 0; i < syms.symbol_count(); ++i) {
      auto it = notation.names.find(syms.symbols()[i]);
      if (it != notation.names.end()) values[it->second] = p.symbols[i];
    }
    for (std::size_t a = 0; a < syms.angle_count(); ++a) values[notation.names.at(syms.angles()[a])] = p.angles[a];
    for (const auto& [cos_name, angle] : notation.circle_angles) {
      const std::size_t c = syms.symbol_index(cos_name), s = syms.circle_of(c)->sin_index;
      values[angle] = std::atan2(p.symbols[s], p.symbols[c]);
    }
    std::string joined;
    for (const auto& line : to_latex_lines(f, notation)) joined += line + " ";
    const double printed = deprit::testing::LatexEvaluator(values)(joined);
    const double exact = evaluate<double>(f, p.symbols, p.angles);
    ASSERT_NEAR(printed, exact, 1e-11 * (1 + deprit::testing::magnitude(f, p))) << what << ": " << joined;
  }
}

TEST(LatexPaperForm, ReadsBackToTheSeriesProperty) {
  deprit::testing::RandomSeries random(2026);
  deprit::testing::RandomSeriesOptions o;
  o.terms = 12;
  for (int trial = 0; trial < 200; ++trial) {
    const Series f = random(o);
    if (!f.is_zero()) expect_reads_back(f, trial % 3, random, "random series " + std::to_string(trial));
  }
}

TEST(LatexPaperForm, TheOrderFourTheoryReadsBack) {
  const SeriesDocument doc = read_series_file(DEPRIT_THEORY_JSON);
  deprit::testing::RandomSeries random(4);
  for (const auto& [name, f] : doc.series)
    if (!f.is_zero()) expect_reads_back(f, attitude::variables_of(name), random, name);
}

}  // namespace
