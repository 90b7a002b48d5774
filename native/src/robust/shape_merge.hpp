// Before the two sweeps are merged: where they label a segment differently
// in a frame, the shape decides, not the confidences. Each sweep's labels of
// the segment's fit set are fitted rigidly to its (measured) reference shape;
// when one sweep's labels fit far better, the other sweep's differing labels
// of that segment lose their confidence, so the merge takes the better set.
// Consecutive frames where the sweeps differ the same way are one decision,
// on the residuals summed over them (frame by frame only where the sums do
// not decide): a sweep keeps its labels from frame to frame, and deciding
// each frame alone exchanged a barely told pair back and forth.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// labels/confidence and other_labels/other_confidence: (frames x points) of
// the two sweeps; the confidences of the worse-fitting sweep's differing
// cells are set to 0. noise: distance (m) below which residuals tell nothing.
// Returns the number of (frame, segment) decisions taken.
long prefer_sweep_by_shape(const BodyModel& body, const PointFrames& take, const std::int32_t* labels,
                           float* confidence, const std::int32_t* other_labels, float* other_confidence, double noise);

}  // namespace mocaplabel::robust
