// A user's corrections of a labeling, as hard constraints: "this point at this
// frame is that marker" (or no marker), carried along the point's trajectory.
// The labelers impose them wherever they write labels, so a tracker that
// reaches a corrected frame continues from the corrected body and carries the
// fix into the rest of the take.
#pragma once

#include <cstdint>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel {

struct Correction {
  Index frame = 0;  // row of the take
  Index column = 0;  // slot of the take
  int marker = -1;  // marker index, -1: the point is no marker (a ghost)
};

// Per cell (frames, points) the label the corrections force, or kFree. A
// correction holds from its frame on along its point's trajectory: the point
// of the same fragment id in each next frame where fragments are given (in
// whichever slot), else its slot while that holds a point; where two
// overlap, the one later in the list wins, and a marker forced onto a point
// is forced off every other point of those frames.
class ForcedLabels {
 public:
  static constexpr std::int32_t kFree = -2;

  // Throws InvalidArgument naming the correction when its frame or column is
  // outside the take, its cell holds no point or its marker is not one of
  // `markers`.
  ForcedLabels(const PointFrames& take, const std::int32_t* fragments, const std::vector<Correction>& corrections,
               int markers);

  bool empty() const { return cells_.empty(); }
  // Null when there are no corrections.
  const std::int32_t* data() const { return cells_.empty() ? nullptr : cells_.data(); }

 private:
  std::vector<std::int32_t> cells_;
};

// Writes the forced labels of (frames, points) cells into labels (confidence 1,
// 0 for a point forced to be no marker) and takes a forced marker off every
// other point of its frame. forced may be null (nothing to do).
void impose_forced(const std::int32_t* forced, Index frames, Index points, std::int32_t* labels, float* confidence);

}  // namespace mocaplabel
