// Parameters of the self-organizing-map labeler (Weber, Ben Amor, Alexander,
// IEEE VR 2008). The defaults are the paper's optimum for epsilon, sigma and
// lpm; max_iterations and tolerance are ours (the paper leaves them open).
#pragma once

#include <vector>

#include "mocaplabel/core/param_table.hpp"

namespace mocaplabel {

// The initialisers are the defaults; som_param_table() (params.cpp) gives each
// member its range and help.
struct SomParams {
  double epsilon = 0.049;
  double sigma = 0.03;
  double lpm = 0.4;
  int max_iterations = 50;
  double tolerance = 1e-4;
  bool symmetric_lengths = false;

  // Throws InvalidArgument naming the first value outside its range.
  void validate() const;
};

// Every member of SomParams, in declaration order.
const std::vector<ParamInfo<SomParams>>& som_param_table();

}  // namespace mocaplabel
