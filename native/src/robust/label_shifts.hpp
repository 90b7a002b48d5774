// Stretch-level check for labels shifted along a segment: after a gap a
// label can come back on the point of another marker of its segment, that
// marker's label on the next one, and the first label's own point returns
// unlabeled (the sacrum's point labeled as the right ASIS, the ASIS's own
// point free, the sacrum's label on a wrist swinging past the hip). No
// exchange or rotation sees it: the true point is in no label's hands.
// Per segment (its own markers, two or more) and frame where its labels do
// not keep their distances, the shifts back are tried: a label moves to a
// free point within the segment's reach, the label of the point it held
// may follow it (a chain of two), and a marker of the segment left
// unlabeled may take the point freed last. A shift, keyed by the fragments
// it moves, is applied over those frames when, summed over at least 10
// of them, the segment's distances fit ten times better after it.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// fragments: (frames x points) trajectory ids (-1 = none); required (a
// shift is judged over a fragment's frames). labels, confidence: (frames x
// points), updated in place (a label moves with its confidence). tolerance,
// slack as in RobustParams (metres). Returns how many shifts were applied.
int undo_label_shifts(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                      std::int32_t* labels, float* confidence, double tolerance, double slack);

}  // namespace mocaplabel::robust
