// The generic LaTeX document of a problem's theory: which variables each series is a function
// of, the left sides, the document's sections and notation (the model's [latex] table, a
// refused unsafe name), and pdflatex on the documents of the shipped models.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "deprit/io/model_file.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/problem_document.hpp"
#include "deprit/model/theory_document.hpp"

namespace {
using namespace deprit;

const std::string kModels = DEPRIT_MODELS_DIR;

// The theory.json a generate --model writes: the series, and the order, gauge and model text.
SeriesDocument theory_of(const Problem& p, int order, bool transformations = true,
                         const std::string& gauge = kZeroMeanGauge) {
  const Theory t = build_theory(p, order, {}, transformations, gauge);
  return {t.symbols, named_series(t), {{"order", std::to_string(order)}, {"gauge", gauge}, {"model", p.text}}};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const Problem& duffing() {
  static const Problem p = read_model_file(kModels + "/duffing.toml");
  return p;
}

const Problem& pendulum() {
  static const Problem p = read_model_file(kModels + "/pendulum.toml");
  return p;
}

// duffing.toml with a [latex] table appended.
Problem duffing_with(const std::string& latex) {
  std::ifstream in(kModels + "/duffing.toml");
  std::ostringstream text;
  text << in.rdbuf() << "\n[latex]\n" << latex << "\n";
  return read_model(text.str(), "duffing-latex.toml");
}

TEST(ProblemDocument, VariablesOfEachSeries) {
  const Problem& d = duffing();
  EXPECT_EQ(problem_variables_of(d, "H_1"), 0);
  EXPECT_EQ(problem_variables_of(d, "rate_J"), 0);
  EXPECT_EQ(problem_variables_of(d, "K1_3"), 1);
  EXPECT_EQ(problem_variables_of(d, "W1_2"), 1);
  EXPECT_EQ(problem_variables_of(d, "n_theta"), 1);
  EXPECT_EQ(problem_variables_of(d, "T1_direct_theta"), 1);
  EXPECT_EQ(problem_variables_of(d, "T1_inverse_J"), 0);
  for (const char* unused : {"K2_0", "n_J", "T1_direct_x", "K1_01", "K1_", "W0_1", "rate_beta", "", "T1_sideways_J"})
    EXPECT_EQ(problem_variables_of(d, unused), -1) << unused;
  // For the paper's problem, the same stages as the paper's document's, series by series.
  const Theory t = build_theory(attitude::problem(), 2, {}, true);
  for (const auto& [name, f] : named_series(t))
    EXPECT_EQ(problem_variables_of(attitude::problem(), name), attitude::variables_of(name)) << name;
}

TEST(ProblemDocument, LeftSides) {
  const Problem& d = duffing();
  EXPECT_EQ(problem_latex_left_side(d, "H_1"), "H_{1}");
  EXPECT_EQ(problem_latex_left_side(d, "K1_2"), "K_{2}");  // one stage: no stage mark
  EXPECT_EQ(problem_latex_left_side(d, "W1_1"), "W_{1}");
  EXPECT_EQ(problem_latex_left_side(d, "n_theta"), "n_{\\theta}");
  EXPECT_EQ(problem_latex_left_side(d, "rate_theta"), "\\dot{\\theta}");
  EXPECT_EQ(problem_latex_left_side(d, "rate_J"), "\\dot{J}");
  EXPECT_EQ(problem_latex_left_side(d, "T1_direct_theta"), "\\theta - \\theta'");  // old − new
  EXPECT_EQ(problem_latex_left_side(d, "T1_inverse_J"), "J' - J");                // new − old
  EXPECT_EQ(problem_latex_left_side(d, "K2_}\\input{x}"), "\\text{K2\\_\\}\\textbackslash{}input\\{x\\}}");
  const Problem& a = attitude::problem();
  EXPECT_EQ(problem_latex_left_side(a, "K1_4"), "K^{(1)}_{4}");
  EXPECT_EQ(problem_latex_left_side(a, "W2_1"), "W^{(2)}_{1}");
  EXPECT_EQ(problem_latex_left_side(a, "T1_direct_mu"), "\\mu - \\mu'");
  EXPECT_EQ(problem_latex_left_side(a, "T2_inverse_ell"), "\\ell'' - \\ell'");
  EXPECT_EQ(problem_latex_left_side(a, "T2_direct_M"), "M' - M'");  // M changes only in the first stage
}

TEST(ProblemDocument, OneEquation) {
  const SeriesDocument doc = theory_of(duffing(), 2);
  const std::string e = problem_latex_equation(duffing(), "K1_1", *doc.find("K1_1"));
  EXPECT_EQ(e.rfind("\\begin{align*}\n  K_{1} &= ", 0), 0u) << e;
  EXPECT_TRUE(contains(e, "J'")) << e;  // the mean action
  EXPECT_TRUE(contains(e, "\\beta")) << e;
  const std::string w = problem_latex_equation(duffing(), "W1_1", *doc.find("W1_1"));
  EXPECT_TRUE(contains(w, "\\theta'")) << w;
  const std::string h = problem_latex_equation(duffing(), "H_1", *doc.find("H_1"));
  EXPECT_TRUE(contains(h, "\\theta") && !contains(h, "\\theta'")) << h;  // the original variables
}

TEST(ProblemDocument, TheDuffingDocument) {
  const SeriesDocument doc = theory_of(duffing(), 4);
  const std::string tex = problem_latex_document(duffing(), doc);
  EXPECT_EQ(tex.rfind("\\documentclass", 0), 0u);
  EXPECT_TRUE(contains(tex, "\\title{deprit: the theory of order 4 of the model \\texttt{duffing}}"));
  // The description, escaped.
  EXPECT_TRUE(contains(tex, "Duffing oscillator p\\textasciicircum{}2/2 + q\\textasciicircum{}2/2"));
  EXPECT_TRUE(contains(tex, "$\\beta$ is a parameter."));
  EXPECT_TRUE(contains(tex, "The canonical pairs are $(\\theta, J)$."));
  EXPECT_TRUE(contains(tex, "The Lie transform averages $\\theta$; a prime marks the mean variables."));
  EXPECT_TRUE(contains(tex, "Gauge \\texttt{zero-mean}"));
  EXPECT_TRUE(contains(tex, "\\section*{Averaging of $\\theta$, the normal form}"));
  EXPECT_TRUE(contains(tex, "$n_{\\theta} = \\partial K/\\partial J'$"));
  // Every series of the theory has its equation, in the order Hamiltonian, normal form,
  // frequencies, generators, transformations, equations of motion.
  for (const auto& [name, f] : doc.series)
    EXPECT_TRUE(contains(tex, problem_latex_left_side(duffing(), name) + " &=")) << name;
  std::size_t at = 0;
  for (const char* lhs : {"H_{0} &=", "H_{1} &=", "K_{0} &=", "K_{4} &=", "n_{\\theta} &=", "W_{1} &=", "W_{4} &=",
                          "\\theta - \\theta' &=", "J - J' &=", "\\theta' - \\theta &=", "J' - J &=",
                          "\\dot{\\theta} &=", "\\dot{J} &="}) {
    const std::size_t next = tex.find(lhs);
    ASSERT_NE(next, std::string::npos) << lhs;
    EXPECT_GT(next, at) << lhs;
    at = next;
  }
  EXPECT_EQ(tex.substr(tex.size() - 15), "\\end{document}\n");
  DocumentOptions brief;
  brief.brief = true;
  brief.title = "Brief";
  const std::string short_doc = problem_latex_document(duffing(), doc, brief);
  EXPECT_TRUE(contains(short_doc, "\\title{Brief}"));
  EXPECT_TRUE(contains(short_doc, "n_{\\theta} &="));
  EXPECT_FALSE(contains(short_doc, "W_{1} &="));
  EXPECT_FALSE(contains(short_doc, "\\dot{J} &="));
}

TEST(ProblemDocument, ThePendulumDocumentWithoutTransformations) {
  const SeriesDocument doc = theory_of(pendulum(), 6, false);
  const std::string tex = problem_latex_document(pendulum(), doc);
  EXPECT_TRUE(contains(tex, "order 6 of the model \\texttt{pendulum}"));
  EXPECT_FALSE(contains(tex, "parameter"));  // the pendulum has none
  EXPECT_TRUE(contains(tex, "H_{6} &="));
  EXPECT_FALSE(contains(tex, "H_{7} &="));  // an incomplete Hamiltonian: H_0 … H_N
  EXPECT_TRUE(contains(tex, "K_{6} &="));
  EXPECT_TRUE(contains(tex, "W_{6} &="));
  EXPECT_TRUE(contains(tex, "\\dot{\\theta} &="));
  EXPECT_FALSE(contains(tex, "Transformation equations"));  // none computed: no empty section
}

TEST(ProblemDocument, TheModelsLatexNamesAreUsed) {
  const Problem p = duffing_with("names = { J = \"\\\\mathcal{J}\", theta = \"\\\\vartheta\", beta = \"b\" }");
  EXPECT_EQ(problem_latex_left_side(p, "T1_direct_theta"), "\\vartheta - \\vartheta'");
  EXPECT_EQ(problem_latex_left_side(p, "rate_J"), "\\dot{\\mathcal{J}}");
  const std::string tex = problem_latex_document(p, theory_of(p, 2));
  EXPECT_TRUE(contains(tex, "\\mathcal{J}'"));
  EXPECT_TRUE(contains(tex, "$b$ is a parameter."));
  EXPECT_FALSE(contains(tex, "\\theta"));
  EXPECT_FALSE(contains(tex, "\\beta"));
}

TEST(ProblemDocument, MaxPrimesAndFactorOrder) {
  const Problem p = duffing_with("max_primes = { J = 0 }\nfactor_order = [\"J\", \"beta\"]");
  EXPECT_EQ(problem_latex_left_side(p, "T1_direct_J"), "J - J");
  // J unprimed (at most 0 primes) and before beta; by default J' after beta.
  EXPECT_EQ(problem_latex_equation(p, "K1_1", *theory_of(p, 1).find("K1_1")),
            "\\begin{align*}\n  K_{1} &= \\frac{3 J^{2} \\beta}{8}\n\\end{align*}\n");
  EXPECT_EQ(problem_latex_equation(duffing(), "K1_1", *theory_of(duffing(), 1).find("K1_1")),
            "\\begin{align*}\n  K_{1} &= \\frac{3 \\beta {J'}^{2}}{8}\n\\end{align*}\n");
}

TEST(ProblemDocument, SafeLatexMath) {
  for (const char* ok : {"\\theta", "x_{1}", "\\mathcal{J}'", "\\bar{x}^{(2)}", "\\mathrm{Jz}", "a_1",
                         "\\hat{p}_{\\phi}",
                         "\\,x", "\\{x\\}", "|q|", "\\text{in}"})
    EXPECT_TRUE(is_safe_latex_math(ok)) << ok;
  for (const char* bad : {"", "\\input{/etc/hostname}", "\\def\\x{y}", "x}", "{x", "}{", "$x$", "x % y", "#1", "a&b",
                          "\\", "\\\\", "~", "\\csname x\\endcsname", "\\catcode", "\\'e", "x\ny"})
    EXPECT_FALSE(is_safe_latex_math(bad)) << bad;
  EXPECT_FALSE(is_safe_latex_math(std::string(129, 'x')));
}

// The model travels inside the theory file: its LaTeX is data, and a command is refused.
// The model reader refuses such names at their position (test_model_file.cpp); a Problem
// built in C++ reaches the document with them, which refuses them too.
TEST(ProblemDocument, RefusesNotationThatRunsCommands) {
  EXPECT_THROW(duffing_with("names = { J = \"\\\\input{/etc/hostname}\" }"), ParseError);
  Problem p = duffing();
  p.notation.names["J"] = "\\input{/etc/hostname}";
  EXPECT_THROW(problem_latex_document(p, theory_of(p, 1)), std::invalid_argument);
  EXPECT_THROW(problem_latex_left_side(p, "H_0"), std::invalid_argument);
  Problem q = duffing();
  q.notation.names["theta"] = "\\theta}";
  EXPECT_THROW(problem_latex_document(q, theory_of(q, 1)), std::invalid_argument);
}

TEST(ProblemDocument, RefusesWhatIsNotItsTheory) {
  EXPECT_THROW(problem_latex_document(duffing(), theory_of(pendulum(), 1)), std::invalid_argument);
  SeriesDocument empty{duffing().symbols, {}};
  EXPECT_THROW(problem_latex_document(duffing(), empty), std::invalid_argument);
  EXPECT_THROW(problem_latex_document(duffing(), SeriesDocument{}), std::invalid_argument);
}

TEST(ProblemDocument, TheGaugeSaysWhatItFixes) {
  const Problem& a = attitude::problem();
  const std::string tex = problem_latex_document(a, theory_of(a, 3, false, "paper"));
  EXPECT_TRUE(contains(tex, "Gauge \\texttt{paper}: in stage 1 the part of $W^{(1)}_{3}$ free of $\\mu$ is the value "
                            "at $\\mu = 0$ of its even harmonics; every other generator term has zero mean."))
      << tex.substr(0, 2000);
  EXPECT_TRUE(contains(tex, "\\section*{Stage 2: averaging of $\\ell'$, the normal form}"));
  EXPECT_TRUE(contains(tex, "$\\cos I$") == false);  // the inclinations are state functions, not parameters
  EXPECT_TRUE(contains(tex, "$n$, $\\kappa$, $a_1$ and $a_3$ are parameters."));
}

// pdflatex, where it is installed, compiles each document without an error or an overfull box.
bool on_path(const char* program) {
  return std::system(("command -v " + std::string(program) + " >/dev/null 2>&1").c_str()) == 0;
}

void expect_compiles(const std::string& tex, const std::string& what) {
  std::string dir = (std::filesystem::temp_directory_path() / "deprit-problem-document-XXXXXX").string();
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  {
    std::ofstream out(dir + "/doc.tex");
    out << tex;
  }
  const std::string command = "cd '" + dir +
                              "' && pdflatex -interaction=nonstopmode -halt-on-error -no-shell-escape doc.tex "
                              ">/dev/null 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log(dir + "/doc.log");
  std::string line, problems;
  while (std::getline(log, line))
    if (line.rfind("Overfull", 0) == 0 || line.rfind("! ", 0) == 0) problems += line + "\n";
  EXPECT_EQ(status, 0) << what << ": " << problems;
  EXPECT_TRUE(std::filesystem::exists(dir + "/doc.pdf")) << what;
  EXPECT_EQ(problems, "") << what;
  std::filesystem::remove_all(dir);
}

TEST(ProblemDocument, CompilesWithPdflatex) {
  if (!on_path("pdflatex"))
    GTEST_SKIP() << "pdflatex is not installed (Debian: texlive-latex-base texlive-latex-extra)";
  expect_compiles(problem_latex_document(duffing(), theory_of(duffing(), 5)), "duffing");
  expect_compiles(problem_latex_document(pendulum(), theory_of(pendulum(), 6)), "pendulum");
  // The paper's problem in the generic form: two stages, long equations that must break.
  expect_compiles(problem_latex_document(attitude::problem(), theory_of(attitude::problem(), 3, true, "paper")),
                  "attitude (generic)");
  const Problem named = duffing_with("names = { J = \"\\\\mathcal{J}\" }");
  expect_compiles(problem_latex_document(named, theory_of(named, 3)), "duffing with [latex] names");
}

}  // namespace
