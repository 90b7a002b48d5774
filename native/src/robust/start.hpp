// Where the robust labeler finds the body without any history: the fullest
// frame of each window of a piece is fitted, and of the cheapest fits the one
// whose labels hold best over a stretch of frames either way starts the
// piece. The fullest frames are those with the most ghosts, and a single
// frame's fit cost tells a right fit from a wrong one poorly (another
// subject's template fits every frame mediocrely); a stretch of tracking
// shows which start holds.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/robust/robust_params.hpp"
#include "robust/body_model.hpp"
#include "robust/initialisation.hpp"

namespace mocaplabel::robust {

struct Start {
  Index frame = -1;  // frame the body was found in, -1 = none
  InitResult init;
};

// In each of params.init_candidates equal windows of the take, the frame with
// the most points is fitted; the few cheapest fits are each tracked a short
// stretch either way and the one whose labels fit the body best over the
// stretch starts the take (a fit that ghosts or one frame's coincidence made
// cheap does not hold). gate: residual scale (metres at template size).
Start choose_start(const BodyModel& templ, const PointFrames& take, const std::int32_t* fragments,
                   const RobustParams& params, const Eigen::Vector3d& up, double gate);

// Writes the start's labels and confidences into the take's (frames, points) arrays.
void write_start(const Start& start, const PointFrames& take, double gate, std::int32_t* labels, float* conf);

}  // namespace mocaplabel::robust
