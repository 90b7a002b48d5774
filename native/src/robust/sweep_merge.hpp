// Merging two sweeps over a take (one each way): per frame the labels both
// agree on are surest; where they differ, the more confident wins, and every
// frame stays one-to-one (a marker labels at most one point).
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

// labels/confidence (frames x points) hold the first sweep and receive the
// merge; other_* hold the second sweep.
void merge_sweeps(Index frames, Index points, int markers, std::int32_t* labels, float* confidence,
                  const std::int32_t* other_labels, const float* other_confidence);

}  // namespace mocaplabel::robust
