// Measuring the subject's own marker geometry from a first labeling: for
// each segment, the median marker-to-marker distances over frames where the
// whole fit set is confidently labeled, and as reference shape the frame
// closest to those medians. Replaces the template's geometry when the
// template is another subject.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

// Updates body's fit sets that have enough confident frames (others keep
// their shape). Examines at most about 2000 frames spread over the take.
void measure_subject_geometry(BodyModel& body, const PointFrames& take, const std::int32_t* labels,
                              const float* confidence, float min_confidence);

}  // namespace mocaplabel::robust
