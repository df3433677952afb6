// The LaTeX document of the theory of any problem (model/problem.hpp), from the series of its
// theory.json: the model's name and description, the Hamiltonian H_m, each stage's normal
// form K<s>_m under the angle it averages, the frequencies n_<angle>, then (unless brief)
// the generators W<s>_m, the transformation equations T<s>_{direct,inverse}_<coordinate> and
// the equations of motion rate_<coordinate>. The notation is the problem's
// (Problem::latex_notation: one prime per stage, default_latex_name, the model's [latex]
// table); the paper's own document is attitude::theory_latex_document, and
// model/documents.hpp picks between them.
#pragma once

#include <string>
#include <string_view>

#include "deprit/io/json.hpp"
#include "deprit/model/problem.hpp"

namespace deprit {

struct DocumentOptions {
  std::string title;   // default: the theory's order and the model's name
  bool brief = false;  // the Hamiltonian, the normal forms and the frequencies only
};

// The documents' preamble (the paper's and the generic one): article, A4 with 2 cm margins,
// amsmath and amssymb, display breaks allowed across pages.
const char* latex_document_preamble();

// Whether a piece of math-mode LaTeX written by a model's author (its [latex] notation,
// which travels inside a theory file and so is data too) can only typeset: at most 128
// characters of letters, digits, spaces and ' _ ^ ( ) [ ] , . + - * / | < > =, braces that
// balance, \, \; \: \! \{ \} \|, and control words from a fixed list — the Greek letters,
// \ell \hbar \imath \jmath \partial \nabla \infty \prime \star \ast \circ \bullet
// \dagger, the fonts \mathrm \mathit \mathbf \mathsf \mathtt \mathcal \mathbb \mathfrak
// \boldsymbol \operatorname \text, the accents \bar \tilde \hat \check \breve \acute
// \grave \dot \ddot \vec \widetilde \widehat \overline \underline. No other command
// (\input, \def, \catcode …), no $ % # & ~, no unbalanced group.
bool is_safe_latex_math(std::string_view tex);

// Which stage's variables the named series of the problem's theory is a function of (0 the
// original ones, s those after s transformations), as attitude::variables_of: K<s>_m, W<s>_m
// and T<s>_direct_* in stage s, T<s>_inverse_* in stage s − 1, H_m and rate_* in stage 0,
// n_* in the last stage; −1 for a name the theory does not use.
int problem_variables_of(const Problem& problem, const std::string& series_name);

// The left side of the equation that prints the named series: H_{m}; K_{m} and W_{m} for a
// problem of one stage, K^{(s)}_{m} and W^{(s)}_{m} otherwise; n_{\theta}; \dot{\theta};
// \theta - \theta' for T1_direct_theta (old minus new), \theta' - \theta for the inverse. A
// name the theory does not use is printed as text, escaped.
std::string problem_latex_left_side(const Problem& problem, const std::string& series_name);

// One series as its equation (align*), in the notation of the variables it is a function of
// (those of stage 0 for a name the theory does not use): `deprit show --format latex`.
std::string problem_latex_equation(const Problem& problem, const std::string& series_name, const Series& f);

// The whole document, for pdflatex (long equations break across lines and pages).
// std::invalid_argument when the series are not over the problem's symbols or lack the
// normal form of its first stage (K1_0), or when the model's LaTeX notation is not
// is_safe_latex_math (the model may come from a theory file: it is data too).
std::string problem_latex_document(const Problem& problem, const SeriesDocument& theory,
                                   const DocumentOptions& options = {});

}  // namespace deprit
