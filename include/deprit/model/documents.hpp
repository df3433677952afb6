// The LaTeX of a theory.json, whichever problem it is the theory of: `deprit latex` and
// `deprit show --format latex` call these.
//
// A theory generated from a model carries the model file's text as its "model" property
// (model/problem.hpp, Problem::text). The problem read from it is the paper's when it is the
// paper's structurally — its symbols, canonical pairs, state-function rules, Hamiltonian and
// plan (angles and gauges) equal attitude::problem()'s, whatever its name, comments or
// notation — and then the document is the paper's (attitude::theory_latex_document, in the
// paper's order and notation); any other problem gets the generic one
// (problem_latex_document, in the model's notation). A theory without the property, written
// before theories carried their model, is the paper's when its symbol set is the attitude
// model's; any other is refused.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "deprit/io/json.hpp"
#include "deprit/model/problem.hpp"
#include "deprit/model/problem_document.hpp"

namespace deprit {

// Whether the problem is the paper's (attitude::problem()), compared as above.
bool is_papers_problem(const Problem& problem);

// The problem of the theory's "model" property, read with read_model (ParseError whose
// source is "<model of SOURCE>"), or nullopt when it has none.
std::optional<Problem> theory_model(const SeriesDocument& theory, std::string_view source = "theory");

// The whole document. std::invalid_argument, naming `source`, when the theory has no
// "model" property and is not over the attitude model's symbols ("… has no "model"
// property: regenerate it with deprit generate --model FILE"), or when the chosen document
// refuses it (not a theory, series over other symbols than the model's).
std::string theory_latex_document(const SeriesDocument& theory, const DocumentOptions& options = {},
                                  std::string_view source = "theory");

// One series of the theory as its equation, in the same notation as the document: the
// paper's left side and primes for the paper's problem, the model's otherwise.
// std::invalid_argument when the theory has no series of that name, or as above.
std::string series_latex_equation(const SeriesDocument& theory, const std::string& name,
                                  std::string_view source = "theory");

}  // namespace deprit
