// The whole theory as a LaTeX document, in the paper's notation and order: the Hamiltonian
// (3.1), the first-stage normal form K_{0,m} (3.5), the double-averaged K_m (3.7), the
// secular frequencies (3.9), then the generators, the transformation equations and the
// equations of motion (2.11). Read from the series of a theory.json (deprit-series-1).
#pragma once

#include <string>

#include "deprit/io/json.hpp"
#include "deprit/model/problem_document.hpp"

namespace deprit::attitude {

// The generic document's options: here the default title is "deprit: the double-averaged
// attitude theory of order N", and brief keeps (3.1), (3.5), (3.7), (3.9) only.
using DocumentOptions = deprit::DocumentOptions;

// Which variables a series of the theory is a function of (0 osculating, 1 primed, 2
// double-primed, see latex_notation), from its name; -1 for a name the theory does not use.
int variables_of(const std::string& series_name);

// The left side of the equation that prints the named series, e.g. "K_{0,4}",
// "\mu - \mu'" for T1_direct_mu.
std::string latex_left_side(const std::string& series_name);

// Throws std::invalid_argument when the document lacks the series of a theory.
std::string theory_latex_document(const SeriesDocument& theory, const DocumentOptions& options = {});

}  // namespace deprit::attitude
