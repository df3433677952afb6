// Model files, format "deprit-model-1": a perturbation problem written by hand in TOML
// (docs/models.md has every key, the expression grammar and a tutorial). For example:
//
//   format = "deprit-model-1"
//   name = "duffing"
//   [symbols]
//   momenta = ["J"]
//   parameters = ["beta"]
//   angles = ["theta"]
//   canonical_pairs = [["theta", "J"]]
//   [hamiltonian]
//   complete = true
//   H_0 = "J"
//   H_1 = "beta*J^2*sin(theta)^4"
//   [[plan]]
//   angle = "theta"
//
// Every error is a ParseError "file:line:column: message" at the offending key or value:
// TOML syntax, a missing or unknown key, a value of the wrong type, a name that is not an
// identifier ([A-Za-z][A-Za-z0-9_]*, at most 32 characters, not cos or sin) or is declared
// twice, a momentum without its angle, an expression that is not a finite Poisson series
// over the declared symbols (io/expression.hpp), a derivative rule that depends on an angle
// or contradicts a circle pair (c ∂c/∂p + s ∂s/∂p ≠ 0), a plan that names no angle, an
// unknown one or one twice, an undeclared gauge.
#pragma once

#include <string>
#include <string_view>

#include "deprit/io/json.hpp"
#include "deprit/model/problem.hpp"

namespace deprit {

inline constexpr const char* kModelFormat = "deprit-model-1";
// A model is a few kilobytes; a larger file (or one that is not a regular file) is refused
// before it is read (io/input_file.hpp).
inline constexpr std::size_t kMaxModelBytes = std::size_t(1) << 22;

// Throws ParseError; `source` names the input in error messages.
Problem read_model(std::string_view text, std::string_view source = "<model>");
// std::runtime_error naming the path if it cannot be read; ParseErrors whose source is the path.
Problem read_model_file(const std::string& path);

// [A-Za-z][A-Za-z0-9_]*, at most 32 characters, and not a reserved word (cos, sin).
bool is_model_identifier(std::string_view name);

}  // namespace deprit
