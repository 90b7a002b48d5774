// Stretch-level check for two markers of one segment that the segment's own
// distances cannot tell apart: a forearm's two wrist markers (the distance
// between them is all the segment has), a thigh's lateral and medial knee
// markers (as far from the thigh marker both). A marker of an adjacent
// segment, a witness, often can: the elbow marker is 5 mm farther from one
// wrist marker than from the other in every frame of a run, the lateral ankle
// nearer the lateral knee. Distances across a joint follow the pose, but the
// difference of two of them to one witness often keeps its sign and size;
// the take shows which, and a stretch where it is the other way round is the
// pair exchanged.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// For every two own markers (a, b) of a segment that its other markers do
// not tell apart (every distance to them differs by less than a tolerance;
// the rest are the pair check's, chain_check.hpp), and every own marker e of
// an adjacent segment: D = |a - e| - |b - e| per frame as labeled. e is a
// witness where the take shows D with the template's sign in at least a
// third of its frames, that sign steady along the fragments (it turns over
// in at most 1 % of the frames: not a difference that follows the pose),
// both distances steady in those frames (spread under half the tolerance,
// as the pair check's steady joint distances: a toe's to the shank markers
// follow the ankle) and its size well clear of its spread and of the noise.
// Over each stretch where a and b are labeled on the same fragments (or one
// of them is, and the one unlabeled point at the pair's distance stands in
// for the other), the pair is exchanged (or the label moved to that point)
// when its witnesses show D the other way round beyond doubt (the mean at
// least half the take's size the other way, four standard errors from zero;
// two witnesses where the pair has two) and none shows it as labeled; one
// decision per segment and frame, the best shown. Witnesses whose distances
// follow the pose still tell where the difference is large: any pair's
// stretch is also exchanged when two of them or more, their template
// differences a tolerance or more and never turned over by a tolerance
// either way along the fragments (a foot's markers seen from the shank at
// push-off are), show D the other way round by a tolerance in 95 % of its
// frames, at half to twice its size elsewhere in the take (more or less is
// a third point, a label on a ghost), and none shows it as labeled so.
// Before the stretches, whole takes: any two own markers of a segment are
// exchanged over the take when two witnesses or more (no steadiness asked)
// show D the other way round in 95 % of its frames or more, by a tolerance
// or more (the template's difference that large too), and none shows it as
// labeled so; one pair per segment (none where two are shown alike): a
// template of another subject can start a pair exchanged that no stretch
// shows (the shank's upper and front markers, with 2 mm of noise).
// The whole check runs again on the labels it leaves, up to three times,
// while it exchanges any: three markers labeled round in a cycle (a head's,
// turned round, which another subject's head shape can fit better) take two.
// fragments: (frames x points) trajectory ids, -1 = none; may be null.
// labels: (frames x points), updated in place. tolerance: the length
// tolerance (metres, at the template's size). Returns how many stretches
// and takes were exchanged.
int exchange_witnessed_stretches(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                                 std::int32_t* labels, double tolerance);

}  // namespace mocaplabel::robust
