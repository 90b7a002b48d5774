// Take-level checks for two markers of a segment labeled the wrong way
// round over the take: by handedness (a build-invariant sign) and by the
// distances to the markers around them. When most sampled frames say so, the
// two labels are exchanged over the take.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// Handedness: three markers of a segment and its parent's marker span a
// tetrahedron whose orientation (sign of its volume) no rigid motion
// changes and any exchange of two of them flips, whatever the subject's size
// or build. When most frames show the template's sign flipped (and the
// template's tetrahedron is far from flat), the exchange that fits the
// shape best is undone.
// labels: (frames x points), updated in place. Both return how many pairs were exchanged.
int exchange_by_handedness(const BodyModel& body, const PointFrames& take, std::int32_t* labels);

// The same over every reference distance, across joints too: two markers of
// a segment exchanged break distances to the segments around them (a right
// hip marker labeled left sits far from the right thigh) even where the
// segment's own shape is symmetric. A frame votes for an exchange when the
// labels break the tolerances and the exchanged ones keep them; most frames
// where both are labeled must vote. tolerance and slack as in RobustParams
// (metres; slack tripled across a joint).
int exchange_by_neighbours(const BodyModel& body, const PointFrames& take, std::int32_t* labels, double tolerance,
                           double slack);

}  // namespace mocaplabel::robust
