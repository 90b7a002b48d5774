#include "robust/shape_merge.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "robust/rigid_fit.hpp"
#include "robust/tracker_constants.hpp"

namespace mocaplabel::robust {
namespace {

// Over a stretch of at least this many frames the summed residuals decide
// when one side's are at most this share of the other's: noise averages out
// over the frames, and a pair the segment's shape barely tells apart (the
// forearm's two wrist markers, with the elbow) fits 3-4 times better the
// right way summed while single frames rarely reach the frame's ratio.
constexpr size_t kLongStretch = 10;
constexpr double kLongStretchRatio = 0.5;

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
  for (Eigen::Index k = 0; k < src.rows(); ++k)
    r += (t.apply(src.row(k).transpose()) - dst.row(k).transpose()).squaredNorm();
  return r;
}

// One frame where the two sweeps label a set differently, with the same
// markers both ways: the fits' residuals and the cells each side would lose.
struct Disagreement {
  double ra, rb, floor;
  std::vector<Index> a_cells, b_cells;  // differing own-marker cells of each sweep
};

// Consecutive frames where the sweeps differ on a set in the same way (the
// same own markers on the same other points): each sweep keeps its labels
// from frame to frame, so the stretch is one choice, not one per frame.
struct Stretch {
  std::vector<int> pattern;
  std::vector<Disagreement> frames;
};

// Which sweep fits better by ra against rb above the noise floor: +1 the
// first, -1 the second, 0 neither clearly.
int better(double ra, double rb, double floor, double ratio = tracker_detail::kExchangeRatio) {
  if (ra < ratio * rb && rb > floor) return 1;
  if (rb < ratio * ra && ra > floor) return -1;
  return 0;
}

void zero(float* confidence, const std::vector<Index>& cells) {
  for (Index c : cells) confidence[c] = 0.0f;
}

// Decides a closed stretch: on the residuals summed over its frames, else
// (neither side clearly better over the stretch) frame by frame.
long decide(const Stretch& st, float* confidence, float* other_confidence) {
  double ra = 0.0, rb = 0.0, floor = 0.0;
  for (const Disagreement& d : st.frames) ra += d.ra, rb += d.rb, floor += d.floor;
  const bool long_stretch = st.frames.size() >= kLongStretch;
  const int whole = better(ra, rb, floor, long_stretch ? kLongStretchRatio : tracker_detail::kExchangeRatio);
  long decisions = 0;
  for (const Disagreement& d : st.frames) {
    const int b = whole != 0 ? whole : better(d.ra, d.rb, d.floor);
    if (b == 0) continue;
    ++decisions;
    if (b > 0) zero(other_confidence, d.b_cells);
    else zero(confidence, d.a_cells);
  }
  return decisions;
}

}  // namespace

long prefer_sweep_by_shape(const BodyModel& body, const PointFrames& take, const std::int32_t* labels,
                           float* confidence, const std::int32_t* other_labels, float* other_confidence, double noise) {
  const int n_markers = body.marker_count();
  const Index points = take.points;
  const std::vector<FitSet>& sets = body.fit_sets();
  std::vector<Index> slot_a(static_cast<size_t>(n_markers)), slot_b(slot_a.size());
  std::vector<int> rows, pattern;
  std::vector<Index> sa, sb;
  std::vector<Stretch> open(sets.size());
  std::vector<Index> last_frame(sets.size(), -2);
  long decisions = 0;
  auto close = [&](size_t k) {
    if (!open[k].frames.empty()) decisions += decide(open[k], confidence, other_confidence);
    open[k].frames.clear();
  };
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
    for (size_t k = 0; k < sets.size(); ++k) {
      const FitSet& set = sets[k];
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
      // The difference's pattern: for each own marker, the set row whose
      // point the other sweep gives it (-1: a point outside the set).
      pattern.clear();
      for (int i = 0; i < set.own; ++i) {
        const Index want = slot_a[static_cast<size_t>(set.markers[static_cast<size_t>(i)])];
        int row = -1;
        for (size_t j = 0; j < set.markers.size(); ++j)
          if (want >= 0 && slot_b[static_cast<size_t>(set.markers[j])] == want) row = static_cast<int>(j);
        pattern.push_back(row);
      }
      if (last_frame[k] != f - 1 || pattern != open[k].pattern) {
        close(k);
        open[k].pattern = pattern;
      }
      last_frame[k] = f;
      Disagreement d{fit_residual(set, rows, sa, take, f),
                     fit_residual(set, rows, sb, take, f),
                     noise * noise * static_cast<double>(rows.size()),
                     {},
                     {}};
      for (int i = 0; i < set.own; ++i) {
        const size_t m = static_cast<size_t>(set.markers[static_cast<size_t>(i)]);
        if (slot_a[m] == slot_b[m]) continue;
        if (slot_a[m] >= 0) d.a_cells.push_back(take.cell(f, slot_a[m]));
        if (slot_b[m] >= 0) d.b_cells.push_back(take.cell(f, slot_b[m]));
      }
      open[k].frames.push_back(std::move(d));
    }
  }
  for (size_t k = 0; k < sets.size(); ++k) close(k);
  return decisions;
}

}  // namespace mocaplabel::robust
