// The paper's error measure (Eq. 2) of a SOM labeling.
#pragma once

#include <cstdint>
#include <vector>

#include "mocaplabel/core/labeling.hpp"
#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel {

struct SomError {
  std::vector<double> per_frame;  // (frames): NaN where a frame has no labeled point
  double mean = 0.0;  // over the frames with a value; NaN when there are none
};

// Eq. 2 per frame, E = sqrt((n / max_n)^2 + mean_i |x_i - s_i|): n the
// iterations the frame used, x_i its labeled points, s_i the neuron (position)
// each is labeled with, in metres. Needs the labeling's positions. Throws
// InvalidArgument when the labeling does not match the points, has no
// positions, or max_iterations < 1.
SomError som_error(const Labeling& labeling, const PointFrames& points, int max_iterations);

}  // namespace mocaplabel
