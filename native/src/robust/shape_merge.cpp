#include "mocaplabel/robust/shape_merge.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "mocaplabel/robust/rigid_fit.hpp"
#include "robust/tracker_constants.hpp"

namespace mocaplabel::robust {
namespace {

// Sum of squared residuals of the rigid fit of the set's shape rows `rows`
// onto the points the slots name in frame f.
double fit_residual(const FitSet& set, const std::vector<int>& rows, const std::vector<Index>& slots,
                    const PointFrames& take, Index f) {
  Eigen::MatrixX3d src(static_cast<Eigen::Index>(rows.size()), 3), dst(src.rows(), 3);
  for (size_t k = 0; k < rows.size(); ++k) {
    src.row(static_cast<Eigen::Index>(k)) = set.shape.row(rows[k]);
    const float* p = take.point(f, slots[k]);
    dst.row(static_cast<Eigen::Index>(k)) << p[0], p[1], p[2];
  }
  const RigidTransform t = fit_rigid(src, dst, {});
  double r = 0.0;
  for (Eigen::Index k = 0; k < src.rows(); ++k) r += (t.apply(src.row(k).transpose()) - dst.row(k).transpose()).squaredNorm();
  return r;
}

}  // namespace

long prefer_sweep_by_shape(const BodyModel& body, const PointFrames& take, const std::int32_t* labels,
                           float* confidence, const std::int32_t* other_labels, float* other_confidence,
                           double noise) {
  const int n_markers = body.marker_count();
  const Index points = take.points;
  std::vector<Index> slot_a(static_cast<size_t>(n_markers)), slot_b(slot_a.size());
  std::vector<int> rows;
  std::vector<Index> sa, sb;
  long decisions = 0;
  for (Index f = 0; f < take.frames; ++f) {
    const std::int32_t* la = labels + f * points;
    const std::int32_t* lb = other_labels + f * points;
    if (std::memcmp(la, lb, static_cast<size_t>(points) * sizeof(std::int32_t)) == 0) continue;
    std::fill(slot_a.begin(), slot_a.end(), -1);
    std::fill(slot_b.begin(), slot_b.end(), -1);
    for (Index s = 0; s < points; ++s) {
      if (la[s] >= 0 && la[s] < n_markers) slot_a[static_cast<size_t>(la[s])] = s;
      if (lb[s] >= 0 && lb[s] < n_markers) slot_b[static_cast<size_t>(lb[s])] = s;
    }
    for (const FitSet& set : body.fit_sets()) {
      bool differ = false, same_markers = true;
      rows.clear();
      sa.clear();
      sb.clear();
      for (size_t i = 0; i < set.markers.size(); ++i) {
        const size_t m = static_cast<size_t>(set.markers[i]);
        if (static_cast<int>(i) < set.own && slot_a[m] != slot_b[m]) differ = true;
        if ((slot_a[m] >= 0) != (slot_b[m] >= 0)) same_markers = false;
        if (slot_a[m] < 0 || slot_b[m] < 0) continue;
        rows.push_back(static_cast<int>(i));
        sa.push_back(slot_a[m]);
        sb.push_back(slot_b[m]);
      }
      // Only the same markers labeled both ways compare fairly (fewer
      // markers always fit better), and three are needed for a shape.
      if (!differ || !same_markers || rows.size() < 3) continue;
      const double ra = fit_residual(set, rows, sa, take, f), rb = fit_residual(set, rows, sb, take, f);
      const double floor = noise * noise * static_cast<double>(rows.size());
      const bool a_better = ra < tracker_detail::kExchangeRatio * rb && rb > floor;
      const bool b_better = rb < tracker_detail::kExchangeRatio * ra && ra > floor;
      if (!a_better && !b_better) continue;
      ++decisions;
      const Index* worse_slots = a_better ? slot_b.data() : slot_a.data();
      const Index* better_slots = a_better ? slot_a.data() : slot_b.data();
      float* worse_conf = (a_better ? other_confidence : confidence) + f * points;
      for (int i = 0; i < set.own; ++i) {
        const size_t m = static_cast<size_t>(set.markers[static_cast<size_t>(i)]);
        if (worse_slots[m] != better_slots[m] && worse_slots[m] >= 0) worse_conf[worse_slots[m]] = 0.0f;
      }
    }
  }
  return decisions;
}

}  // namespace mocaplabel::robust
