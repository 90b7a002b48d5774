// The second sweep starts at the far ends of the first (the piece's first
// and last seen frames), where the first sweep's errors have had the longest
// to build up: on the run, a wrist's label took an acromion's point after a
// gap 130 frames from the start and the acromion's label went to the other
// acromion; 320 frames on, the first sweep's last frame seeded the second
// sweep with the same labels. A fresh one-frame
// start there (as the first sweep's own) is a second opinion: where it fits
// the body better than the first sweep's labels, the labels it disagrees
// with leave the seed, and the second sweep finds those markers itself.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// templ: the template as given (the start's); frame: the seed frame;
// up: unit vertical; gate: the start's residual gate (metres, template
// scale). labels/confidence: (frames x points), row `frame` updated in
// place. Returns how many labels left the seed.
int drop_doubtful_seed_labels(const BodyModel& templ, const PointFrames& take, Index frame, const Eigen::Vector3d& up,
                              double gate, std::int32_t* labels, float* confidence);

}  // namespace mocaplabel::robust
