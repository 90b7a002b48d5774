// What every labeling method returns for a take, in flat row-major buffers so
// the bindings can hand them to NumPy without copying.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel {

struct Labeling {
  Index frames = 0;
  Index points = 0;  // slots per frame, as in the input
  Index markers = 0;  // markers of the skeleton model
  std::vector<std::int32_t> labels;  // (frames, points): marker index, -1 = unlabeled or no point
  std::vector<float> confidence;  // (frames, points): in [0, 1], 0 where unlabeled
  std::vector<float> positions;  // (frames, markers, 3): fitted marker positions (SOM neurons)
  std::vector<std::int32_t> iterations;  // (frames): adaptation iterations used (0 where not iterative)
  // Asked for (the robust method's trace_stages): the stages that ran, and
  // per cell (frames, points) the index of the stage that last changed its
  // label, -1 where none did. Empty otherwise.
  std::vector<std::string> stage_names;
  std::vector<std::int8_t> changed_by;

  Labeling() = default;
  Labeling(Index frames_, Index points_, Index markers_)
      : frames(frames_),
        points(points_),
        markers(markers_),
        labels(static_cast<size_t>(frames_ * points_), -1),
        confidence(static_cast<size_t>(frames_ * points_), 0.0f),
        positions(static_cast<size_t>(frames_ * markers_ * 3), 0.0f),
        iterations(static_cast<size_t>(frames_), 0) {}
};

}  // namespace mocaplabel
