// deprit compare: the Section 4 experiments, written as CSV, plots and a summary.
#pragma once

#include <string>

#include "../../cli/arguments.hpp"
#include "deprit/model/comparison.hpp"

namespace deprit::cli {

struct CompareCommand {
  ComparisonOptions options;
  std::string orders;  // "A..B": the order sweep instead of one order
  std::string reference = "auto";  // parse_reference: auto, double or quad
  std::string out;
};

void run_compare(const CompareCommand& command, bool quiet);

}  // namespace deprit::cli
