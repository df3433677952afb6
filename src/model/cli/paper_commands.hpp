// The paper's own subcommands and options (San-Juan, Lopez & Lopez 2012): the ordered
// Hamiltonian (3.1), the double-averaged states of Section 4's cases, the Section 4
// comparison with a numerical integration, and propagation in Andoyer variables from a
// case, a JSON input or six numbers, with the CSV columns t,ell,mu,nu,L,M,N,lambda.
// Everything else on the command line is generic over the problem (src/cli/).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "../../cli/arguments.hpp"
#include "compare.hpp"
#include "deprit/model/attitude.hpp"

namespace deprit::cli {

// What `deprit propagate` needs beyond the generic options for the paper's problem.
struct PaperPropagateOptions {
  std::string case_name, input;
  double periods = 1, gm = attitude::kPaperGM;
  std::string spin = "axial";
};

// The help of --state and --params for the paper's problem's forms of them.
extern const char* const kPaperStateHelp;
extern const char* const kPaperParamsHelp;
extern const char* const kPaperGaugeHelp;

// The osculating attitude along the theory, as CSV t,ell,mu,nu,L,M,N,lambda.
void propagate_paper(const PropagateRequest& request, const PaperPropagateOptions& options, bool quiet);

// The subcommands hamiltonian, mean and compare, and propagate's options --case, --input,
// --periods, --gm and --spin (returned, for the options that exclude them). The object
// holds the parsed values: it must outlive app.parse().
class PaperCommands {
 public:
  void add_subcommands(CLI::App& app, const bool& quiet, const Examples& example);
  std::vector<CLI::Option*> add_propagate_options(CLI::App& propagate);
  const PaperPropagateOptions& propagate_options() const { return propagate_; }

 private:
  struct MeanOptions {
    std::string case_name;
    int order = 4;
    std::string gauge = "paper";  // the printed states of Section 4 are of this gauge (docs/units.md)
    std::string method = "newton";
    double gm = attitude::kPaperGM;
    std::string spin = "axial";
    bool json = false;
  };
  static void mean(const MeanOptions& o, bool quiet);
  MeanOptions mean_;
  CompareCommand compare_;
  PaperPropagateOptions propagate_;
};

}  // namespace deprit::cli
