// Emits C++ source that evaluates a set of Poisson series fast, in any floating type.
//
// The emitted module is a header theory.hpp and units tables_common.cpp, tables_0.cpp …,
// with two evaluation paths:
//  * any floating type (double, long double, Boost.Multiprecision), header-only templates
//    over static tables, compiling in seconds at any order:
//    - `Workspace<T>`: what the series share at one point, computed once — the powers of
//      every symbol that occur, cos and sin of every needed multiple of each angle by the
//      Chebyshev recurrence from one cos/sin pair, cos and sin of every trigonometric
//      argument by the addition formulas, and every monomial in the non-Horner symbols;
//    - per series, a Horner program (static tables: terms grouped by trigonometric
//      argument, then by monomial, the polynomial in the two Horner symbols — the circle
//      cosines — in nested Horner form) and its exact coefficients as text, converted once
//      per type;
//    - `template <class T> T NAME(const Workspace<T>&)` and `evaluate_series(name, w)`;
//  * double, straight-line code: series whose names agree up to their last '_' form a
//    group (T1_direct_theta … T1_direct_J → T1_direct), evaluated by one function
//    `fast::GROUP(symbols, angles, out)` (or `evaluate_group(g, …)`) in two steps, also
//    callable apart: `GROUP_coefficients(symbols, c)`, the coefficient of every
//    trigonometric argument — the same Horner schemes, the coefficients as double literals
//    (nearest to the exact rationals), the powers and monomials computed once and only as
//    far as the group needs them, the terms split into parts of at most terms_per_part
//    terms spread over the units, so that even order 8 compiles in well under a minute at
//    -O2 — and `GROUP_combine(c, angles, out)`, cos and sin of the arguments from one
//    cos/sin pair per angle and the sums.
// The text is deterministic.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "deprit/kernel/series.hpp"

namespace deprit {

struct CppModuleOptions {
  std::string name_space = "deprit_theory";  // C++ namespace of the emitted code
  std::string header = "theory.hpp";         // file name of the header
  std::size_t units = 4;                     // translation units tables_*.cpp (at least)
  std::size_t terms_per_part = 2000;         // terms per straight-line function, at most
  std::size_t terms_per_unit = 12000;        // more units when the straight-line code is larger
                                             // (0: exactly `units`)
  std::string banner;                        // comment placed at the top of every file
};

struct EmittedFile {
  std::string name;  // relative file name
  std::string text;
};

// Throws std::invalid_argument for an empty set, mixed symbol sets, a series name that is
// not a C++ identifier, or groups whose function names would collide.
std::vector<EmittedFile> emit_cpp(const std::vector<std::pair<std::string, Series>>& series,
                                  const CppModuleOptions& options = {});

}  // namespace deprit
