// A take as the labelers see it: per frame a padded list of 3D points in any
// order, NaN where a slot holds no point. Points are float32 xyz, row-major
// (frames, max_points, 3), in metres. The view does not own the data.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace mocaplabel {

using Index = std::int64_t;

struct PointFrames {
  const float* xyz = nullptr;
  Index frames = 0;
  Index points = 0;  // slots per frame

  const float* point(Index frame, Index slot) const { return xyz + (frame * points + slot) * 3; }
  bool present(Index frame, Index slot) const {
    const float* p = point(frame, slot);
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
  }
  Eigen::Vector3d at(Index frame, Index slot) const {
    const float* p = point(frame, slot);
    return {p[0], p[1], p[2]};
  }
};

}  // namespace mocaplabel
