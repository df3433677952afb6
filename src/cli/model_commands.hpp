// The subcommands' paths for a model file (docs/models.md): propagation of any problem.
#pragma once

#include <optional>
#include <string>

#include "arguments.hpp"
#include "deprit/model/problem.hpp"

namespace deprit::cli {

// Per order of each stage, on stderr: "stage 1 (theta), order 3: 12 terms, 0.001 s".
StageProgress stage_progress(const Problem& problem, bool quiet);

struct ModelPropagateOptions {
  std::string model;
  std::string gauge = kZeroMeanGauge;
  std::optional<double> t_end;  // t_k = k T/K, k = 0..K (--steps K), unless --times
};

// The osculating state along the theory, as CSV: t, the angles, the momenta (pair order).
void propagate_model(const PropagateRequest& request, const ModelPropagateOptions& options, bool quiet);

}  // namespace deprit::cli
