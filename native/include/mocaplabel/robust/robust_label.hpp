// The robust labeler (`--method robust`): finds the body in the best of a few
// frames (no T-pose, any yaw, place and size), tracks it through the take
// both ways, merges the sweeps, re-measures the subject's own geometry in
// between, and lets each fragment keep one label.
#pragma once

#include <cstdint>

#include <vector>

#include "mocaplabel/core/corrections.hpp"
#include "mocaplabel/core/labeling.hpp"
#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/core/progress.hpp"
#include "mocaplabel/robust/robust_params.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"

namespace mocaplabel::robust {

// take: (frames, points, 3) metres, NaN = empty slot. fragments: null or
// (frames, points) trajectory ids (-1 = none). up_axis: 0, 1 or 2.
// corrections: hard constraints (ForcedLabels) every stage keeps; the sweeps
// track on from a corrected frame, so a fix reaches the rest of the take.
// Throws InvalidArgument on bad parameters or corrections, Cancelled when
// progress says stop.
Labeling robust_label(const SkeletonModel& model, const PointFrames& take, const std::int32_t* fragments,
                      const RobustParams& params, int up_axis, const ProgressFn& progress,
                      const std::vector<Correction>& corrections = {});

// Checks params; InvalidArgument names the bad one.
void validate(const RobustParams& params);

}  // namespace mocaplabel::robust
