// The interchange format deprit-series-1: a JSON document holding named Poisson series
// that share one symbol set.
//
//   {
//     "format": "deprit-series-1",
//     "symbols": ["x", "y"],
//     "angles": ["t"],
//     "circle_pairs": [],
//     "series": {
//       "f": [
//         ["1/2", [2, 0], "cos", [1]],
//         ["-3", [0, 1], "sin", [2]]
//       ],
//       "g": []
//     }
//   }
//
// Each term is [COEF, [EXPONENTS], "cos"|"sin", [MULTIPLIERS]]: COEF is a string "p" or
// "p/q", EXPONENTS has exactly one integer per symbol and MULTIPLIERS one per angle, all
// in [-127, 127] (the range of the packed keys). "circle_pairs" is our extension: a list
// of [c, s] symbol names bound by c^2 + s^2 = 1; absent means none.
//
// Writer: deterministic, byte-identical across runs. Terms appear in the Series'
// canonical order, one per line; series in the caller's order; "circle_pairs" is always
// written (possibly empty) right after "angles"; the output ends with a newline.
// Coefficients are written in lowest terms.
//
// Reader decisions (scripts depend on these, so they are part of the contract):
//  * Top-level keys may appear in any order; unknown top-level keys are ignored (but must
//    still be valid JSON). A repeated top-level key or series name is an error.
//  * "format", "symbols", "angles" and "series" are required; "format" must be exactly
//    "deprit-series-1". Series names are arbitrary strings (the empty one included).
//  * Symbol and angle names are identifiers (is_identifier): a letter, then letters, digits
//    or '_', at most 32 characters. They are data that reach LaTeX, C++ and messages, so
//    the reader refuses anything else at the name, and the writer does not write it.
//  * Name problems (empty, duplicate, unknown or reused in a circle pair) point at the
//    name; a symbol set the kernel still refuses (too many symbols) points at "symbols",
//    or at "angles" when there are too many angles.
//  * COEF must match -?(0|[1-9][0-9]*)(/[1-9][0-9]*)? — no '+', spaces or leading zeros,
//    a positive denominator. Fractions not in lowest terms ("2/4") are accepted and
//    normalised, so hand-written or foreign documents need not reduce them; a zero
//    coefficient is accepted and its term vanishes.
//  * Exponents and multipliers must be JSON integers written without fraction or
//    exponent part ("2", "-0"; not "2.0" or "2e0").
//  * Each series is built through the canonicalising Series constructor: repeated keys
//    merge, sin/cos arguments are brought to the canonical sign, sin(0) vanishes and
//    circle monomials are reduced. A term the kernel rejects (e.g. a negative power of a
//    circle cosine) is an error located at that term. The reduction of sin^e (e >= 2)
//    makes several terms of one; a document whose terms would expand to more than 16 per
//    term written (plus 65536) is refused before any is built, at the term that passes
//    the bound, so that memory stays in proportion to the file.
//  * Strict JSON (RFC 8259): no comments, no trailing commas, strings must be valid UTF-8
//    without raw control characters; a leading UTF-8 byte-order mark is skipped. Nesting
//    deeper than 128 levels is rejected so hostile input cannot exhaust the stack.
//
// Every error is a ParseError "source:line:column: message" locating the offending token
// (1-based; columns count Unicode code points, a tab counts as one). Syntax errors are
// reported before any semantic error, so a truncated document always says so.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "deprit/io/input_file.hpp"
#include "deprit/kernel/series.hpp"

namespace deprit {

inline constexpr std::size_t kMaxNameLength = 32;
// [A-Za-z][A-Za-z0-9_]*, at most kMaxNameLength characters.
bool is_identifier(std::string_view name);
// A JSON string literal of `s`: quotes, backslashes and control characters escaped.
std::string json_quoted(std::string_view s);

// A theory file larger than this is refused before it is read (order 8 with its
// transformations is 7 MB; each order multiplies the size by about 2.3).
inline constexpr std::size_t kDefaultMaxTheoryBytes = std::size_t(1) << 30;
// The input of deprit propagate is a dozen numbers.
inline constexpr std::size_t kMaxNumberTableBytes = std::size_t(1) << 20;

struct SeriesDocument {
  SymbolSetPtr symbols;
  std::vector<std::pair<std::string, Series>> series;
  // Facts about how the series were made, as (name, text) — for a theory, its "order" and
  // "gauge". Written as the top-level object "properties" of strings, in this order, and
  // only when not empty; read back in the file's order.
  std::vector<std::pair<std::string, std::string>> properties = {};

  // The series of that name, or nullptr.
  const Series* find(std::string_view name) const;
};

class ParseError : public std::runtime_error {
 public:
  ParseError(std::string source, std::size_t line, std::size_t column, const std::string& what);

  const std::string& source() const noexcept { return source_; }
  std::size_t line() const noexcept { return line_; }
  std::size_t column() const noexcept { return column_; }
  // The message without the "source:line:column: " prefix.
  const std::string& message() const noexcept { return message_; }

 private:
  std::string source_;
  std::size_t line_;
  std::size_t column_;
  std::string message_;
};

// Throws std::invalid_argument if doc.symbols is null, a series is built on a different
// (unequal) symbol set, two series share a name, or a name is not valid UTF-8 (any of
// which would make the output unreadable).
std::string write_series_json(const SeriesDocument& doc);
// Throws ParseError; `source` names the input in error messages.
SeriesDocument read_series_json(std::string_view text, std::string_view source = "<input>");

// A JSON object whose members are objects of numbers, such as the input of deprit
// propagate {"state": {"theta": 0.1, …}, "params": {"beta": …}}: group → (name → value), in the
// file's order. ParseError (line:column) on bad syntax, a member that is not an object of
// finite numbers, or a duplicate key.
using NumberTable = std::vector<std::pair<std::string, std::vector<std::pair<std::string, double>>>>;
NumberTable read_number_table(std::string_view text, std::string_view source = "<input>");
// At most kMaxNumberTableBytes (read_input_file).
NumberTable read_number_table_file(const std::string& path);
// The table as JSON, numbers in %.17g: read_number_table gives the same table back.
std::string write_number_table(const NumberTable& table);

// std::runtime_error naming the path if the file cannot be written or read (write: atomic,
// output_file.hpp; read: a regular file within `limit`, input_file.hpp); parse errors are
// ParseErrors whose source is the path.
void write_series_file(const std::string& path, const SeriesDocument& doc);
SeriesDocument read_series_file(const std::string& path, const InputLimit& limit = {kDefaultMaxTheoryBytes});

}  // namespace deprit
