// Take-level check for exchanged labels: two markers of a segment labeled
// the wrong way round fit the segment's reference shape worse than the
// exchanged pair (unless the shape is symmetric), frame after frame. When
// most sampled frames say so, the two labels are exchanged over the take.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/robust/body_model.hpp"

namespace mocaplabel::robust {

// labels: (frames x points), updated in place. Returns how many pairs were exchanged.
int exchange_mirrored_labels(const BodyModel& body, const PointFrames& take, std::int32_t* labels);

}  // namespace mocaplabel::robust
