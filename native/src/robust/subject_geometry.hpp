// Measuring the subject's own marker geometry from a first labeling: for
// each segment, the median marker-to-marker distances over frames where the
// whole fit set is confidently labeled, and as reference shape the frame
// closest to those medians. Replaces the template's geometry when the
// template is another subject.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// Updates body's fit sets that have enough confident frames (others keep
// their shape). Examines at most about 2000 frames spread over the take.
// Returns per fit set how far each distance between two of the segment's own
// markers strayed from its measured length (the spread, as across joints),
// empty for a set not measured: a rigid pair strays by soft tissue and
// noise, a label that sat on a ghost or on a neighbour's point by more.
// forced (ForcedLabels' cells, or null): a set with enough frames where the
// user corrected one of its own markers is measured on those frames only
// (the user looked at them; the rest may be labeled by a wrong geometry).
std::vector<Eigen::MatrixXd> measure_subject_geometry(BodyModel& body, const PointFrames& take,
                                                      const std::int32_t* labels, const float* confidence,
                                                      float min_confidence, const std::int32_t* forced = nullptr);

// The calibrated body: each fit set of `calibrated` (the template at the
// subject's size) takes measured's distance between two of its own markers
// wherever that distance strayed no more than `tolerance` (own_spread as
// measure_subject_geometry returns it); a distance that strayed more did not
// join two markers of one rigid segment as labeled (a ghost or a neighbour's
// point held a label) and keeps the template's length. Shapes and joint
// spreads stay the template's.
void calibrate_rigid_lengths(BodyModel& calibrated, const BodyModel& measured,
                             const std::vector<Eigen::MatrixXd>& own_spread, double tolerance);

}  // namespace mocaplabel::robust
