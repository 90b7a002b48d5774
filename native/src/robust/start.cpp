#include "start.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "robust/frame_points.hpp"
#include "robust/tracker.hpp"

namespace mocaplabel::robust {
namespace {

// Frames either way a candidate start is tracked to be judged
// (RobustParams::judged_starts): longer than most ghosts live (a reflection
// or two merged markers lasts a few to a few dozen frames).
constexpr Index kHeldReach = 30;

std::vector<Start> start_candidates(const BodyModel& templ, const PointFrames& take, const Eigen::Vector3d& up,
                                    double gate, int n) {
  std::vector<Start> out;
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
    out.push_back(Start{pick, initialise_frame(templ, fp.xyz, up, gate)});
  }
  std::stable_sort(out.begin(), out.end(), [](const Start& a, const Start& b) { return a.init.cost < b.init.cost; });
  return out;
}

// The mean structure cost (labels_structure_cost) over the frames within
// `reach` of the start, of the labels a tracker carries there from it: a
// start that a ghost or one frame's coincidence made cheap does not hold.
double held_cost(const Start& start, const BodyModel& templ, const PointFrames& take, const std::int32_t* fragments,
                 const RobustParams& params, const Eigen::Vector3d& up, double gate, Index reach) {
  const Index lo = std::max<Index>(0, start.frame - reach), hi = std::min(take.frames, start.frame + reach + 1);
  const PointFrames stretch{take.xyz + lo * take.points * 3, hi - lo, take.points};
  const std::int32_t* stretch_fragments = fragments ? fragments + lo * take.points : nullptr;
  const size_t cells = static_cast<size_t>(stretch.frames * stretch.points);
  std::vector<std::int32_t> labels(cells, -1);
  std::vector<float> confidence(cells, 0.0f);
  const Start here{start.frame - lo, start.init};
  write_start(here, stretch, gate, labels.data(), confidence.data());
  BodyModel body = templ;
  body.scale_shapes(start.init.scale);
  Tracker tracker(body, templ, stretch, stretch_fragments, params, up);
  tracker.sweep(here.frame, stretch.frames - 1, 0, SweepOutput{labels.data(), confidence.data(), nullptr});
  FramePoints fp;
  // No prediction: a segment with too few labels to fit costs as unlabeled.
  const Eigen::MatrixX3d no_prediction = Eigen::MatrixX3d::Zero(templ.marker_count(), 3);
  double total = 0.0;
  for (Index f = 0; f < stretch.frames; ++f) {
    gather_frame(stretch, f, fp);
    total +=
        labels_structure_cost(body, fp, labels.data() + f * stretch.points, no_prediction, gate * start.init.scale);
  }
  return total / static_cast<double>(std::max<Index>(1, stretch.frames));
}

}  // namespace

Start choose_start(const BodyModel& templ, const PointFrames& take, const std::int32_t* fragments,
                   const RobustParams& params, const Eigen::Vector3d& up, double gate) {
  std::vector<Start> candidates = start_candidates(templ, take, up, gate, params.init_candidates);
  if (candidates.empty()) return Start{};
  const size_t judged = std::min<size_t>(static_cast<size_t>(params.judged_starts), candidates.size());
  if (judged == 1) return std::move(candidates.front());
  size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < judged; ++i) {
    const double c = held_cost(candidates[i], templ, take, fragments, params, up, gate, kHeldReach);
    if (c < best_cost) best_cost = c, best = i;
  }
  return std::move(candidates[best]);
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
