#include "start.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "robust/frame_points.hpp"

namespace mocaplabel::robust {
Start choose_start(const BodyModel& templ, const PointFrames& take, const Eigen::Vector3d& up, double gate, int n) {
  Start best;
  FramePoints fp;
  const Index windows = std::max<Index>(1, std::min<Index>(n, take.frames));
  for (Index w = 0; w < windows; ++w) {
    const Index lo = take.frames * w / windows, hi = take.frames * (w + 1) / windows;
    Index pick = -1, most = -1;
    for (Index f = lo; f < hi; ++f) {
      Index count = 0;
      for (Index s = 0; s < take.points; ++s) count += take.present(f, s) ? 1 : 0;
      if (count > most) most = count, pick = f;
    }
    if (pick < 0 || most < 3) continue;
    gather_frame(take, pick, fp);
    InitResult r = initialise_frame(templ, fp.xyz, up, gate);
    if (best.frame < 0 || r.cost < best.init.cost) best = Start{pick, std::move(r)};
  }
  return best;
}

void write_start(const Start& start, const PointFrames& take, double gate, std::int32_t* labels, float* conf) {
  FramePoints fp;
  gather_frame(take, start.frame, fp);
  const auto& a = start.init.point_of_marker;
  const double g2 = gate * gate * start.init.scale * start.init.scale;
  for (size_t m = 0; m < a.size(); ++m) {
    if (a[m] < 0) continue;
    const Index cell = take.cell(start.frame, fp.slots[static_cast<size_t>(a[m])]);
    const double d2 = (fp.xyz.row(a[m]) - start.init.fitted.row(static_cast<Eigen::Index>(m))).squaredNorm();
    labels[cell] = static_cast<std::int32_t>(m);
    conf[cell] = static_cast<float>(std::exp(-4.5 * d2 / g2));
  }
}

}  // namespace mocaplabel::robust
