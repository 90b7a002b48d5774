// A tracker that has lost the body looks for it again with a whole-body
// search; where the search finds nothing better it waits longer before the
// next (Tracker::maybe_reinitialise), so a take the template cannot fit costs
// a search every few frames, not every frame, and a body that comes back is
// still found soon after.
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robust/body_model.hpp"
#include "robust/tracker.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

constexpr Index kScattered = 200;  // frames of points strewn anywhere
constexpr Index kBack = 100;  // then the figure, in rigid poses

struct LostThenFound {
  SkeletonModel model = robust_test::figure();
  BodyModel body{model};
  std::vector<float> xyz;
  PointFrames take;
  std::vector<std::int32_t> labels;
  std::vector<float> conf;

  LostThenFound() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> anywhere(-1.5, 1.5);
    const Eigen::Index n = model.marker_count();
    for (Index f = 0; f < kScattered; ++f)
      for (Eigen::Index r = 0; r < n; ++r)
        for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(anywhere(rng) + (c == 2 ? 1.5 : 0.0)));
    const Eigen::MatrixX3d pose = robust_test::random_rigid_pose(model.rest(), rng, 0.001, 0.5);
    for (Index f = 0; f < kBack; ++f)
      for (Eigen::Index r = 0; r < n; ++r)
        for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(pose(r, c) + (c == 0 ? 0.002 * f : 0.0)));
    take = PointFrames{xyz.data(), kScattered + kBack, n};
    labels.assign(static_cast<size_t>(take.frames * take.points), -1);
    conf.assign(labels.size(), 0.0f);
  }
  LostThenFound(const LostThenFound&) = delete;  // take points into xyz
  LostThenFound& operator=(const LostThenFound&) = delete;

  Index labeled(Index f) const {
    Index n = 0;
    for (Index s = 0; s < take.points; ++s) n += labels[static_cast<size_t>(take.cell(f, s))] >= 0 ? 1 : 0;
    return n;
  }
};

TEST(RobustTrackerReinit, ASearchThatFindsNothingWaitsLongerBeforeTheNext) {
  LostThenFound x;
  const RobustParams params;  // the tracker keeps a reference
  Tracker tracker(x.body, x.body, x.take, nullptr, params, Eigen::Vector3d::UnitZ());
  tracker.sweep(0, x.take.frames - 1, 0, SweepOutput{x.labels.data(), x.conf.data(), nullptr});
  // Waits of 1, 2, 4, 8 and then 16 frames: about 200 / 17 + 5 tries over
  // the scattered frames (one a frame without the waits).
  EXPECT_LE(tracker.reinitialisations_tried(), kScattered / 8);
  EXPECT_GE(tracker.reinitialisations_tried(), kScattered / 17);
  // The figure is found again within the longest wait of its return.
  EXPECT_GE(tracker.reinitialisations(), 1);
  EXPECT_EQ(x.labeled(kScattered + 17), x.model.marker_count());
  EXPECT_EQ(x.labeled(x.take.frames - 1), x.model.marker_count());
}

}  // namespace
}  // namespace mocaplabel::robust
