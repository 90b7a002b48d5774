// Stretch-level check for chains of one-marker segments (shoulder -> elbow
// -> wrist): the take-level exchange checks need two or more markers of a
// segment, so an elbow and a wrist exchanged after both were hidden (each
// took the other's point when they came back) stay exchanged. The distances
// to the markers around them tell: the point labeled elbow sits at the upper
// arm's length from the shoulder, a wrist mostly does not. The same check
// runs for every two of a segment's own markers: the take-level checks undo an
// exchange of the whole take, not one that a gap started and the next ended.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// For every pair of markers that are each the only marker of their segment,
// on adjacent segments (one borrows the other as its fit set's parent
// marker): over each stretch of consecutive frames where both are labeled,
// exchanges the two labels when most of the stretch's frames break the
// distances to the other neighbours as labeled and keep them exchanged.
// A stretch also ends where either label moves to another fragment
// (fragments: (frames x points) trajectory ids, -1 = none; may be null).
// labels: (frames x points), updated in place. tolerance, slack as in
// RobustParams (metres; slack tripled across a joint, or the measured
// spread of the distance when larger). Returns how many stretches were exchanged.
int exchange_chain_stretches(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                             std::int32_t* labels, double tolerance, double slack);

// The same stretch check for every two (and every three, rotated) of a
// segment's own markers. measured: the body with the subject's measured
// geometry (may be null): its steady joint distances join the sums.
int exchange_set_stretches(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                           std::int32_t* labels, double tolerance, double slack, const BodyModel* measured = nullptr);

}  // namespace mocaplabel::robust
