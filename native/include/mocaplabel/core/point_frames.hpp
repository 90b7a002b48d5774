// A take as the labelers see it: per frame a padded list of 3D points in any
// order, NaN where a slot holds no point. Points are float32 xyz, row-major
// (frames, max_points, 3), in metres. The view does not own the data.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "mocaplabel/core/checks.hpp"

namespace mocaplabel {

using Index = std::int64_t;

struct PointFrames {
  const float* xyz = nullptr;
  Index frames = 0;
  Index points = 0;  // slots per frame

  // The flat index of a (frame, slot) cell, for the per-cell arrays beside the
  // points (labels, fragments, confidence); checked in checked builds.
  Index cell(Index frame, Index slot) const {
    MOCAPLABEL_CHECK_INDEX(frame >= 0 && frame < frames && slot >= 0 && slot < points);
    return frame * points + slot;
  }
  const float* point(Index frame, Index slot) const { return xyz + cell(frame, slot) * 3; }
  bool present(Index frame, Index slot) const {
    const float* p = point(frame, slot);
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  }
  Eigen::Vector3d at(Index frame, Index slot) const {
    const float* p = point(frame, slot);
    return {p[0], p[1], p[2]};
  }
};

// Throws InvalidArgument when a take gives a labeler nothing to label: no
// frames, or every sample missing. Both labelers call it first.
void require_points(const PointFrames& take);

}  // namespace mocaplabel
