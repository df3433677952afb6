// What the subcommands share in reading their arguments and writing numbers.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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

}  // namespace deprit::cli
