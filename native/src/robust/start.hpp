// Where the robust labeler finds the body without any history: of the
// fullest frame of each window of a piece, the one whose template fit is
// cheapest. With ghosts the fullest frames are those with the most ghosts,
// and the single-frame fit cost of another subject's template does not tell
// a right fit from a wrong one reliably (see docs/labeling.md, open problems).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"
#include "robust/initialisation.hpp"

namespace mocaplabel::robust {

struct Start {
  Index frame = -1;  // frame the body was found in, -1 = none
  InitResult init;
};

// In each of n equal windows of the take, the frame with the most points;
// the candidate whose template fit is cheapest wins. gate: residual scale
// (metres at template size).
Start choose_start(const BodyModel& templ, const PointFrames& take, const Eigen::Vector3d& up, double gate, int n);

// Writes the start's labels and confidences into the take's (frames, points) arrays.
void write_start(const Start& start, const PointFrames& take, double gate, std::int32_t* labels, float* conf);

}  // namespace mocaplabel::robust
