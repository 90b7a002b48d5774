// Parameters of the self-organizing-map labeler (Weber, Ben Amor, Alexander,
// IEEE VR 2008). The defaults are the paper's optimum for epsilon, sigma and
// lpm; max_iterations and tolerance are ours (the paper leaves them open).
#pragma once

namespace mocaplabel {

struct SomParams {
  double epsilon = 0.049;   // learning rate of the winning neuron (Eq. 1)
  double sigma = 0.03;      // neighbourhood width in metres (Eq. 1); also the confidence scale
  double lpm = 0.4;         // learning rate of the other neurons, as a multiple of epsilon
  int max_iterations = 50;  // cap on adaptation iterations per frame (max_n of Eq. 2)
  double tolerance = 1e-4;  // metres: a frame has converged when no neuron moved more in an iteration
  // Not in the paper (off by default): the length step moves parent and child
  // half way each instead of the child alone, so visible children drag a hidden
  // parent along (see preserve_segment_lengths).
  bool symmetric_lengths = false;

  // Throws InvalidArgument naming the first bad value: epsilon in (0, 1],
  // sigma > 0, lpm in [0, 1], max_iterations >= 1, tolerance >= 0, all finite.
  void validate() const;
};

}  // namespace mocaplabel
