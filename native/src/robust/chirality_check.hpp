// Take-level mirror (chirality) check for exchanged labels. Two markers a, b
// of one segment labeled the wrong way round make the segment a mirror image
// of itself, which no rigid motion can do: every tetrahedron (a, b, c, d)
// with two further markers c, d that move with the segment (its other
// markers, those of the segments next to it) has its signed volume negated.
// A template of another subject or size keeps these signs where it cannot
// keep the distances, so this decides exchanges the distance checks cannot:
// two ASIS symmetric about the sacrum, the head triangle, a wrist pair
// beside the elbow and the upper arm.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// labels: (frames x points), updated in place. The signs come from the
// template's rest positions (body.rest()); per sampled frame the
// tetrahedra of a pair vote, weighted by how far from flat they are in the
// template and in the frame. A pair whose signs are negated in most sampled
// frames is exchanged over the take. Returns how many pairs were exchanged.
int exchange_by_chirality(const BodyModel& body, const PointFrames& take, std::int32_t* labels);

// The same frame by frame, for stretches where a pair was mirrored for a
// while (a symmetric pelvis turned, a fast-turning hand): in every frame
// each pair's best-conditioned tetrahedra vote; where they say clearly
// mirrored and the segment's shape does not clearly prefer the labels, the
// pair is exchanged in that frame. Returns how many frames changed.
Index exchange_mirrored_frames(const BodyModel& body, const PointFrames& take, std::int32_t* labels);

}  // namespace mocaplabel::robust
