#include "robust/frame_points.hpp"

namespace mocaplabel::robust {

void gather_frame(const PointFrames& take, Index frame, FramePoints& out) {
  out.slots.clear();
  for (Index s = 0; s < take.points; ++s)
    if (take.present(frame, s)) out.slots.push_back(s);
  out.xyz.resize(static_cast<Eigen::Index>(out.slots.size()), 3);
  for (size_t i = 0; i < out.slots.size(); ++i)
    out.xyz.row(static_cast<Eigen::Index>(i)) = take.at(frame, out.slots[i]);
}

}  // namespace mocaplabel::robust
