#include "mocaplabel/core/point_frames.hpp"

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {

void require_points(const PointFrames& take) {
  if (take.frames <= 0) throw InvalidArgument("the take has no frames");
  for (Index f = 0; f < take.frames; ++f)
    for (Index s = 0; s < take.points; ++s)
      if (take.present(f, s)) return;
  throw InvalidArgument("the take has no points: every sample is missing");
}

}  // namespace mocaplabel
