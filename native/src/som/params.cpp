#include "mocaplabel/som/params.hpp"

#include <limits>

namespace mocaplabel {

const std::vector<ParamInfo<SomParams>>& som_param_table() {
  using P = SomParams;
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const std::vector<ParamInfo<P>> table = {
      {"epsilon", &P::epsilon, 0, 1, true, false, "learning rate of the winning neuron (Eq. 1)"},
      {"sigma", &P::sigma, 0, inf, true, true, "neighbourhood width in metres (Eq. 1); also the confidence scale"},
      {"lpm", &P::lpm, 0, 1, false, false, "learning rate of the other neurons, as a multiple of epsilon"},
      // The paper leaves the cap open; a bound keeps a frame from running for ever.
      {"max_iterations", &P::max_iterations, 1, 10000, false, false,
       "cap on adaptation iterations per frame (max_n of Eq. 2)"},
      {"tolerance", &P::tolerance, 0, inf, false, true,
       "metres: a frame has converged when no neuron moved more in an iteration"},
      // Not in the paper (off by default): visible children drag a hidden parent
      // along (see preserve_segment_lengths).
      {"symmetric_lengths", &P::symmetric_lengths, 0, 0, false, false,
       "the length step moves parent and child half way each instead of the child alone"},
  };
  return table;
}

void SomParams::validate() const { validate_params(*this, som_param_table(), "SomParams"); }

}  // namespace mocaplabel
