// Two fragments (trajectories) seen in the same frame are two points, so at
// most one of them is a given marker. Where two fragments both claim one
// label and are seen together in a frame (each labeled with it or unlabeled
// there), the one with less support for it over the take loses that label
// everywhere: a ghost that filled a hidden marker's gap and went on after the
// marker came back loses to the marker's own trajectory.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

// fragments: (frames x points) ids, -1 = none. labels/confidence
// (frames x points) are updated in place. Returns how many (fragment,
// label) claims were dropped.
int drop_coexisting_claims(const PointFrames& take, const std::int32_t* fragments, std::int32_t* labels,
                           float* confidence);

}  // namespace mocaplabel::robust
