#include "robust/seed_check.hpp"

#include <vector>

#include "robust/frame_points.hpp"
#include "robust/initialisation.hpp"

namespace mocaplabel::robust {

int drop_doubtful_seed_labels(const BodyModel& templ, const PointFrames& take, Index frame, const Eigen::Vector3d& up,
                              double gate, std::int32_t* labels, float* confidence) {
  FramePoints fp;
  gather_frame(take, frame, fp);
  if (fp.size() < 3) return 0;
  const InitResult fresh = initialise_frame(templ, fp.xyz, up, gate);
  std::int32_t* row = labels + frame * take.points;
  // Both labelings judged by the start's own cost (each segment's rigid fit,
  // the fresh fit's positions where too few).
  const double cost = labels_structure_cost(templ, fp, row, fresh.fitted, gate * fresh.scale);
  if (cost <= fresh.cost) return 0;
  std::vector<int> fresh_label(fp.slots.size(), -1);
  for (size_t m = 0; m < fresh.point_of_marker.size(); ++m)
    if (fresh.point_of_marker[m] >= 0) fresh_label[static_cast<size_t>(fresh.point_of_marker[m])] = static_cast<int>(m);
  int dropped = 0;
  for (size_t r = 0; r < fp.slots.size(); ++r) {
    const Index s = fp.slots[r];
    if (row[s] < 0 || row[s] == fresh_label[r]) continue;
    row[s] = -1;
    confidence[take.cell(frame, s)] = 0.0f;
    ++dropped;
  }
  return dropped;
}

}  // namespace mocaplabel::robust
