// The SOM labeler over a whole take.
#pragma once

#include <cstdint>
#include <vector>

#include "mocaplabel/core/corrections.hpp"
#include "mocaplabel/core/labeling.hpp"
#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/core/progress.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "mocaplabel/som/params.hpp"

namespace mocaplabel {

// The present points of one frame, one row each, in slot order.
Positions frame_cloud(const PointFrames& points, Index frame);

// Labels a take: the neurons are initialised on frame 0 (som_initialise),
// then every frame starts from the previous frame's neurons and is adapted to
// its points (adapt_frame, with the frame's own random stream from seed).
// Each present point gets the label of its nearest neuron (several points may
// share one, as in the paper) and the confidence exp(-d^2 / (2 sigma^2)) of
// its distance d to that neuron. positions holds the neurons after each
// frame, iterations the iterations used. A frame without points keeps the
// previous neurons with 0 iterations. Throws InvalidArgument on bad params, a
// take without frames or a first frame without points; Cancelled when
// progress asks to stop. corrections (ForcedLabels) hold in the labels, and a
// corrected marker's neuron is moved onto its point before the next frame.
Labeling som_label(const SkeletonModel& model, const PointFrames& points, const SomParams& params,
                   std::uint64_t seed = 0, const ProgressFn& progress = {},
                   const std::vector<Correction>& corrections = {});

}  // namespace mocaplabel
