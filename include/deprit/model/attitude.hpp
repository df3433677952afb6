// The paper's model: an oblate rigid body (A = B) under the gravity-gradient torque of a
// perturber in circular orbit, in Andoyer variables in the orbital rotating frame
// (Section 2), ordered for Deprit's method as in (3.1).
//
// Symbols: M, N, L (momenta), n, kappa, a1, a3 (parameters), and the state functions
// cI = cos I = L/M, sI = sin I, cJ = cos J = N/M, sJ = sin J with the derivatives (3.3).
// To keep the series canonical, N and L never appear explicitly: they are written as
// M cJ and M cI (their exponents stay 0), so that the only relations left among the
// symbols are cI^2 + sI^2 = 1 and cJ^2 + sJ^2 = 1, which the kernel's normal form handles.
//
// The model is models/attitude.toml, compiled into the library (cmake/EmbedText.cmake):
// everything below is read from that one file, the single source of truth; tests/
// test_attitude.cpp checks it against the paper's equations typed by hand.
#pragma once

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "deprit/io/latex.hpp"
#include "deprit/kernel/calculus.hpp"
#include "deprit/kernel/series.hpp"
#include "deprit/model/problem.hpp"

namespace deprit::attitude {

// The exact bytes of models/attitude.toml at build time.
std::string_view model_text() noexcept;
// read_model(model_text(), "models/attitude.toml"), read once (thread-safe); its `text` is
// model_text().
const Problem& problem();

// The deprit-series-1 symbol and angle lists of the attitude model: problem().symbols, one
// shared set.
SymbolSetPtr symbol_set();
// Canonical pairs (ell, L), (mu, M), (nu, N) and the state functions (3.3), on `symbols`,
// which must equal symbol_set() (std::invalid_argument otherwise).
PhaseSpace phase_space(const SymbolSetPtr& symbols);

// H_0, H_1, H_2 of (3.1), with the paper's convention K = Σ H_m / m! (so H_2 carries
// the factor 2! shown in (3.1)), on `symbols` (equal to symbol_set()).
std::array<Series, 3> ordered_hamiltonian(const SymbolSetPtr& symbols);
// The Hamiltonian (2.9): H_0 + H_1 + H_2 / 2.
Series hamiltonian(const SymbolSetPtr& symbols);

// The paper's notation for the functions of one set of variables: stage 0 the osculating
// ones, 1 those after the first transformation (primes), 2 the double-averaged ones. M and
// J change only in the first transformation and N in neither, so they keep at most one
// prime and none, as in (3.7) and (3.9): problem().latex_notation(stage), from the model's
// [latex] table.
LatexNotation latex_notation(int stage);

// Hamilton's equations of the non-averaged problem, derived from (2.9) by the engine
// (the paper's (2.10)–(2.11)): the rates of ℓ, μ, ν, L, M, N under the names rate_ell,
// rate_mu, rate_nu, rate_L, rate_M, rate_N — dq/dt = ∂K/∂p, dp/dt = −∂K/∂q.
std::vector<std::pair<std::string, Series>> equations_of_motion(const SymbolSetPtr& symbols);

}  // namespace deprit::attitude
