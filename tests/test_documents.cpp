// The choice of a theory's document: the paper's for the paper's problem (recognised by its
// structure, with or without the "model" property), the generic one for any other model, a
// clear refusal for a theory that names no model and is not the paper's.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "deprit/io/latex.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/documents.hpp"
#include "deprit/model/theory.hpp"
#include "deprit/model/theory_document.hpp"

namespace {
using namespace deprit;

const std::string kModels = DEPRIT_MODELS_DIR;

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The theory.json of a problem, with its model's text when `with_model`.
SeriesDocument theory_of(const Problem& p, int order, bool with_model = true) {
  const Theory t = build_theory(p, order, {}, true);
  SeriesDocument doc{t.symbols, named_series(t), {{"order", std::to_string(order)}, {"gauge", kZeroMeanGauge}}};
  if (with_model) doc.properties.emplace_back("model", p.text);
  return doc;
}

// The built-in attitude theory, as deprit generate --order N writes it.
SeriesDocument builtin(int order, bool with_model) {
  const attitude::Theory t = attitude::build_theory(order, Gauge::zero_mean, {}, true);
  SeriesDocument doc{t.symbols, attitude::named_series(t), {{"order", std::to_string(order)}, {"gauge", "zero-mean"}}};
  if (with_model) doc.properties.emplace_back("model", std::string(attitude::model_text()));
  return doc;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Documents, ThePapersDocumentForTheAttitudeTheoryWithAndWithoutItsModel) {
  for (bool with_model : {true, false}) {
    const SeriesDocument doc = builtin(3, with_model);
    EXPECT_EQ(theory_latex_document(doc), attitude::theory_latex_document(doc)) << with_model;
    DocumentOptions brief;
    brief.brief = true;
    EXPECT_EQ(theory_latex_document(doc, brief), attitude::theory_latex_document(doc, brief)) << with_model;
  }
  // The checked-in order-4 theory, written before theories carried their model.
  const SeriesDocument old = read_series_file(DEPRIT_THEORY_JSON);
  EXPECT_EQ(theory_latex_document(old), attitude::theory_latex_document(old));
  // The same through models/attitude.toml read from disk.
  const Problem file = read_model_file(kModels + "/attitude.toml");
  const SeriesDocument generated = theory_of(file, 2);
  EXPECT_EQ(theory_latex_document(generated), attitude::theory_latex_document(generated));
}

TEST(Documents, ThePapersProblemIsRecognisedByItsStructureNotItsName) {
  EXPECT_TRUE(is_papers_problem(attitude::problem()));
  // Another name, no comments, no description, another notation: still the paper's problem.
  std::string text = replaced(std::string(attitude::model_text()), "name = \"attitude\"", "name = \"my_body\"");
  text = replaced(text, "factor_order = [\"kappa\", \"a1\", \"a3\", \"n\", \"M\", \"N\", \"L\"]",
                  "factor_order = [\"M\", \"kappa\"]");
  const Problem renamed = read_model(text, "renamed.toml");
  EXPECT_TRUE(is_papers_problem(renamed));
  const SeriesDocument doc = theory_of(renamed, 2);
  EXPECT_EQ(theory_latex_document(doc), attitude::theory_latex_document(doc));
  // Another Hamiltonian, plan or gauge: another problem, the generic document.
  const Problem other_h = read_model(replaced(std::string(attitude::model_text()), "H_1 = \"-n*M*cI\"",
                                              "H_1 = \"-2*n*M*cI\""),
                                     "other.toml");
  EXPECT_FALSE(is_papers_problem(other_h));
  const std::string generic = theory_latex_document(theory_of(other_h, 2));
  EXPECT_TRUE(contains(generic, "of the model \\texttt{attitude}")) << generic.substr(0, 600);
  EXPECT_TRUE(contains(generic, "K^{(2)}_{2} &="));
  EXPECT_FALSE(is_papers_problem(read_model(
      replaced(std::string(attitude::model_text()), "even_harmonics_at_zero = [3]", "even_harmonics_at_zero = [2]"),
      "gauge.toml")));
  EXPECT_FALSE(is_papers_problem(read_model_file(kModels + "/duffing.toml")));
}

TEST(Documents, TheGenericDocumentForDuffing) {
  const Problem duffing = read_model_file(kModels + "/duffing.toml");
  const SeriesDocument doc = theory_of(duffing, 3);
  const std::string tex = theory_latex_document(doc);
  EXPECT_EQ(tex, problem_latex_document(duffing, doc));
  EXPECT_TRUE(contains(tex, "\\theta - \\theta' &="));
  // Through the interchange format, as deprit latex reads it.
  const SeriesDocument read = read_series_json(write_series_json(doc), "duffing.json");
  EXPECT_EQ(theory_latex_document(read), tex);
}

TEST(Documents, TheModelsLatexNamesReachTheDocumentThroughTheTheory) {
  const std::string text = file_text(kModels + "/duffing.toml") + "\n[latex]\nnames = { J = \"\\\\mathcal{J}\" }\n";
  const SeriesDocument doc = read_series_json(write_series_json(theory_of(read_model(text, "named.toml"), 2)));
  const std::string tex = theory_latex_document(doc);
  EXPECT_TRUE(contains(tex, "\\dot{\\mathcal{J}} &=")) << tex.substr(0, 1500);
  const std::string K1 = series_latex_equation(doc, "K1_1");
  EXPECT_TRUE(contains(K1, "{\\mathcal{J}'}^{2}")) << K1;
}

TEST(Documents, TheModelPropertyRoundTrips) {
  const SeriesDocument doc = read_series_json(write_series_json(builtin(2, true)), "theory.json");
  const std::optional<Problem> p = theory_model(doc);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->text, std::string(attitude::model_text()));
  EXPECT_TRUE(is_papers_problem(*p));
  EXPECT_EQ(*p->symbols, *doc.symbols);
  EXPECT_FALSE(theory_model(builtin(2, false)).has_value());
}

TEST(Documents, ATheoryWithoutModelThatIsNotThePapersIsRefused) {
  SeriesDocument doc = theory_of(read_model_file(kModels + "/duffing.toml"), 2, false);
  try {
    theory_latex_document(doc, {}, "old/theory.json");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "old/theory.json has no \"model\" property: regenerate it with deprit generate --model FILE");
  }
  EXPECT_THROW(series_latex_equation(doc, "K1_1"), std::invalid_argument);
}

TEST(Documents, AModelThatDoesNotFitItsSeriesIsRefused) {
  // Duffing's series under the pendulum's model, and the attitude model over Duffing's series.
  SeriesDocument doc = theory_of(read_model_file(kModels + "/duffing.toml"), 2, false);
  doc.properties.emplace_back("model", read_model_file(kModels + "/pendulum.toml").text);
  EXPECT_THROW(theory_latex_document(doc), std::invalid_argument);
  doc.properties.back().second = std::string(attitude::model_text());
  EXPECT_THROW(theory_latex_document(doc), std::invalid_argument);
  // A model that does not read is a ParseError naming the theory.
  doc.properties.back().second = "format = \"deprit-model-1\"\nname = 3\n";
  try {
    theory_latex_document(doc, {}, "bad.json");
    ADD_FAILURE() << "no exception";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.source(), "<model of bad.json>");
  }
}

TEST(Documents, OneSeriesInTheNotationOfItsDocument) {
  for (bool with_model : {true, false}) {
    const SeriesDocument doc = builtin(2, with_model);
    for (const char* name : {"K2_2", "T1_direct_mu", "n_ell", "rate_M"})
      EXPECT_EQ(series_latex_equation(doc, name),
                latex_equation(attitude::latex_left_side(name), *doc.find(name),
                               attitude::latex_notation(attitude::variables_of(name))))
          << name;
  }
  const Problem duffing = read_model_file(kModels + "/duffing.toml");
  const SeriesDocument doc = theory_of(duffing, 2);
  EXPECT_EQ(series_latex_equation(doc, "T1_direct_theta"),
            problem_latex_equation(duffing, "T1_direct_theta", *doc.find("T1_direct_theta")));
  EXPECT_TRUE(contains(series_latex_equation(doc, "n_theta"), "n_{\\theta} &="));
  EXPECT_THROW(series_latex_equation(doc, "no_such_series"), std::invalid_argument);
}

}  // namespace
