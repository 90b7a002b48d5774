// Two fragments (trajectories) seen in the same frame are two points, so at
// most one of them is a given marker. Where two fragments both claim one
// label and are seen together in a frame (each labeled with it or unlabeled
// there), the weaker claim loses that label everywhere: a fragment's main
// (best-supported) label beats another's minority label, else the summed
// confidence decides, strongest claim first: a claim that lost the label
// takes it off no other fragment. A ghost that filled a hidden marker's gap and went on
// after the marker came back loses to the marker's own trajectory; a
// marker's short trajectory keeps its label against a long one that carried
// it for a while by an exchange.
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
