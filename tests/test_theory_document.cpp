// The LaTeX document of a theory: the paper's equations in the paper's order and notation.
#include <gtest/gtest.h>

#include "deprit/io/json.hpp"
#include "deprit/model/theory_document.hpp"

namespace {
using namespace deprit;
using namespace deprit::attitude;

TEST(TheoryDocument, VariablesOfEachSeries) {
  EXPECT_EQ(variables_of("H_2"), 0);
  EXPECT_EQ(variables_of("rate_mu"), 0);
  EXPECT_EQ(variables_of("K1_4"), 1);
  EXPECT_EQ(variables_of("W1_3"), 1);
  EXPECT_EQ(variables_of("K2_4"), 2);
  EXPECT_EQ(variables_of("n_nu"), 2);
  // Direct: functions of the new variables; inverse: of the old ones.
  EXPECT_EQ(variables_of("T1_direct_mu"), 1);
  EXPECT_EQ(variables_of("T1_inverse_mu"), 0);
  EXPECT_EQ(variables_of("T2_direct_ell"), 2);
  EXPECT_EQ(variables_of("T2_inverse_ell"), 1);
  EXPECT_EQ(variables_of("something_else"), -1);
}

TEST(TheoryDocument, LeftSidesInThePapersNotation) {
  EXPECT_EQ(latex_left_side("K1_4"), "K_{0,4}");  // (3.5)
  EXPECT_EQ(latex_left_side("K2_3"), "K_{3}");    // (3.7)
  EXPECT_EQ(latex_left_side("n_ell"), "n_\\ell");  // (3.9)
  EXPECT_EQ(latex_left_side("T1_direct_mu"), "\\mu - \\mu'");
  EXPECT_EQ(latex_left_side("T2_inverse_ell"), "\\ell'' - \\ell'");
  EXPECT_EQ(latex_left_side("T2_direct_M"), "M' - M'");  // M is not changed by the second: the series is empty
}

// Series names come from the file: past a known prefix they are data, escaped.
TEST(TheoryDocument, LeftSidesEscapeTheNames) {
  EXPECT_EQ(latex_left_side("K2_}\\input{x}"), "K_{\\text{\\}\\textbackslash{}}input\\text{\\{}x\\text{\\}}}");
  EXPECT_EQ(latex_left_side("my series {1}"), "\\text{my series \\{1\\}}");
  EXPECT_EQ(latex_left_side("rate_a_b"), "\\frac{da\\_b}{dt}");
  EXPECT_EQ(latex_left_side("T1_direct_$x"), "\\text{\\$}x - \\text{\\$}x");
}

TEST(TheoryDocument, RejectsWhatIsNotATheory) {
  SeriesDocument doc;
  EXPECT_THROW(theory_latex_document(doc), std::invalid_argument);
}

}  // namespace

namespace {
TEST(TheoryDocument, TheOrderFourDocument) {
  const deprit::SeriesDocument doc = deprit::read_series_file(DEPRIT_THEORY_JSON);
  const std::string full = deprit::attitude::theory_latex_document(doc);
  EXPECT_EQ(full.rfind("\\documentclass", 0), 0u);
  EXPECT_NE(full.find("theory of order 4"), std::string::npos);
  for (const char* heading : {"(3.1)", "(3.5)", "(3.7)", "(3.9)", "Transformation equations", "(2.11)"})
    EXPECT_NE(full.find(heading), std::string::npos) << heading;
  // Every series of the theory has its equation, in the paper's order: K_{0,4} before K_4.
  for (const auto& [name, f] : doc.series)
    EXPECT_NE(full.find(deprit::attitude::latex_left_side(name) + " &="), std::string::npos) << name;
  EXPECT_LT(full.find("K_{0,4} &="), full.find("K_{4} &="));
  EXPECT_EQ(full.substr(full.size() - 15), "\\end{document}\n");
  // The gauge recorded in theory.json is named; a document without it names none.
  EXPECT_NE(full.find("Gauge \\texttt{zero-mean}"), std::string::npos);
  deprit::SeriesDocument paper = doc;
  for (auto& [key, value] : paper.properties)
    if (key == "gauge") value = "paper";
  EXPECT_NE(deprit::attitude::theory_latex_document(paper).find("Gauge \\texttt{paper}: the first transformation's"),
            std::string::npos);
  deprit::SeriesDocument bare = doc;
  bare.properties.clear();
  EXPECT_EQ(deprit::attitude::theory_latex_document(bare).find("Gauge"), std::string::npos);
  deprit::attitude::DocumentOptions brief;
  brief.brief = true;
  const std::string short_doc = deprit::attitude::theory_latex_document(doc, brief);
  EXPECT_NE(short_doc.find("n_\\ell &="), std::string::npos);
  EXPECT_EQ(short_doc.find("\\mu - \\mu' &="), std::string::npos);
}
}  // namespace
