// What the subcommands share in reading their arguments and writing numbers.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "deprit/io/output_file.hpp"

namespace deprit::cli {

// The shortest decimal that reads back as v.
std::string number(double v);

// For messages: an argument as given, its middle elided past 24 characters.
std::string shortened(std::string_view text);

// The whole of `text` as a finite double (no leading '+', no trailing characters), or nothing.
std::optional<double> finite_number(std::string_view text);

// A --times file: one time per line, blank lines and surrounding blanks ignored; at most
// 256 MiB (some 15 million times).
std::vector<double> read_times(const std::string& path);

// `count` comma-separated finite numbers; std::invalid_argument naming `what` otherwise.
std::vector<double> numbers_of(const std::string& text, std::size_t count, const char* what);

// NAME=VALUE,NAME=VALUE,…: the pairs in their order, each value finite, no name twice;
// std::invalid_argument naming `option` otherwise.
std::vector<std::pair<std::string, double>> named_numbers(const std::string& text, const char* option);

// `deprit propagate`'s options for every problem.
struct PropagateRequest {
  int order = 4;
  std::string state, params, times_file, out, terms = "full", method = "newton";
  int steps = 100;
};

// Whether a program (gnuplot, pdflatex) is installed: the outputs that need it are skipped
// with a message otherwise.
bool on_path(const std::string& program);

// CLI11's PositiveNumber lets NaN and infinity through, and its Range echoes the argument in
// full: these check the whole text and name the range in words.
CLI::Validator positive_finite();
CLI::Validator finite_real();
CLI::Validator integer_from(long long lo, long long hi);

// The "Examples:" footer of a subcommand's --help, naming the program as it was invoked.
using Examples = std::function<std::string(std::initializer_list<const char*>)>;

// The CSV of a propagation: the header, then row(t) for every time, to `file` (committed
// whole at the end) or, without one, to standard output. The first row is computed before
// the first byte is written, so that a theory that fails at the epoch writes nothing.
void write_rows(const std::string& header, const std::vector<double>& times, const std::function<std::string(double)>& row,
                std::optional<AtomicFile>& file);

}  // namespace deprit::cli
