// The points present in one frame of a take, gathered into a dense matrix
// with the slot each came from.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

struct FramePoints {
  std::vector<Index> slots;  // slot of each row
  Eigen::MatrixX3d xyz;  // one row per present point
  Index size() const { return static_cast<Index>(slots.size()); }
};

// Refills `out` (reusing its storage) with the present points of `frame`.
void gather_frame(const PointFrames& take, Index frame, FramePoints& out);

}  // namespace mocaplabel::robust
