// The stretch-level check for labels shifted along a segment: a rigid
// four-marker segment turned and moved at random (2 mm of noise), every
// point on its own fragment, a new one after each gap.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "robust/body_model.hpp"
#include "robust/label_shifts.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

constexpr int kFrames = 60, kSlots = 5;  // four markers and a stray point

SkeletonModel block_model() {
  MarkerSet set("block", {"block"}, {-1}, {"a", "b", "c", "d"}, {0, 0, 0, 0});
  Positions rest(4, 3);
  rest << 0.0, 0.0, 1.0, 0.12, 0.0, 1.0, 0.0, 0.2, 1.0, 0.05, 0.05, 1.15;
  return SkeletonModel(set, rest);
}

struct Take {
  std::vector<float> xyz;
  std::vector<std::int32_t> fragments, right, labels;
};

// Slot m holds marker m; slot 4 a stray point 6 cm from d in frames 30-59
// (none before). b and c are hidden in frame 29, so from frame 30 on they
// are on new fragments.
Take block_take(const SkeletonModel& model, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::MatrixX3d rest(kSlots, 3);
  rest.topRows(4) = model.rest();
  rest.row(4) = model.rest().row(3) + Eigen::RowVector3d(0.06, 0.0, 0.0);  // the stray point, riding along
  Take t;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::MatrixX3d x = robust_test::random_rigid_pose(rest, rng, 0.002, 1.0);
    for (int s = 0; s < kSlots; ++s) {
      const bool marker = s < 4;
      const bool hidden = (f == 29 && (s == 1 || s == 2)) || (!marker && f < 30);
      for (int c = 0; c < 3; ++c) t.xyz.push_back(hidden ? std::nanf("") : static_cast<float>(x(s, c)));
      t.fragments.push_back(hidden ? -1 : f < 30 || s == 0 || s == 3 ? s : s + 10);
      t.right.push_back(hidden || !marker ? -1 : s);
    }
  }
  t.labels = t.right;
  return t;
}

// From frame 30 on, c's label came back on b's point, c's own point is
// unlabeled and b is unlabeled: c moves back to its point, b takes its own.
TEST(RobustLabelShifts, ALabelOnAMatesPointGoesBackToItsOwnFreePoint) {
  const SkeletonModel model = block_model();
  const BodyModel body(model);
  Take t = block_take(model, 11);
  std::vector<float> confidence(t.labels.size(), 0.8f);
  for (int f = 30; f < kFrames; ++f) {
    t.labels[static_cast<size_t>(f * kSlots + 1)] = 2;
    t.labels[static_cast<size_t>(f * kSlots + 2)] = -1;
  }
  const PointFrames take{t.xyz.data(), kFrames, kSlots};
  EXPECT_GE(undo_label_shifts(body, take, t.fragments.data(), t.labels.data(), confidence.data(), 0.02, 0.08), 1);
  EXPECT_EQ(t.labels, t.right);
}

// A shift along three markers: from frame 30 on, c's label sits on b's
// point, b's on a's point, a is unlabeled and c's own point free (a
// gap-started shift along the segment): undone as one chain of two with
// the freed point to a.
TEST(RobustLabelShifts, AShiftAlongThreeMarkersIsUndoneAsOneChain) {
  const SkeletonModel model = block_model();
  const BodyModel body(model);
  Take t = block_take(model, 13);
  std::vector<float> confidence(t.labels.size(), 0.8f);
  for (int f = 30; f < kFrames; ++f) {
    t.labels[static_cast<size_t>(f * kSlots + 0)] = 1;
    t.labels[static_cast<size_t>(f * kSlots + 1)] = 2;
    t.labels[static_cast<size_t>(f * kSlots + 2)] = -1;
  }
  const PointFrames take{t.xyz.data(), kFrames, kSlots};
  EXPECT_GE(undo_label_shifts(body, take, t.fragments.data(), t.labels.data(), confidence.data(), 0.02, 0.08), 1);
  EXPECT_EQ(t.labels, t.right);
}

// Right labels stay as they are, the stray point beside them unlabeled;
// without fragments nothing is judged.
TEST(RobustLabelShifts, RightLabelsAndAStrayPointAreLeftAlone) {
  const SkeletonModel model = block_model();
  const BodyModel body(model);
  Take t = block_take(model, 12);
  std::vector<float> confidence(t.labels.size(), 0.8f);
  const PointFrames take{t.xyz.data(), kFrames, kSlots};
  EXPECT_EQ(undo_label_shifts(body, take, t.fragments.data(), t.labels.data(), confidence.data(), 0.02, 0.08), 0);
  EXPECT_EQ(t.labels, t.right);
  for (int f = 30; f < kFrames; ++f) t.labels[static_cast<size_t>(f * kSlots + 2)] = -1;
  const std::vector<std::int32_t> before = t.labels;
  EXPECT_EQ(undo_label_shifts(body, take, nullptr, t.labels.data(), confidence.data(), 0.02, 0.08), 0);
  EXPECT_EQ(t.labels, before);
}

}  // namespace
}  // namespace mocaplabel::robust
