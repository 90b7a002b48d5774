// The stretch-level checks for chains of one-marker segments and for two
// markers of one segment: a trunk with
// three markers, an upper arm with only the elbow, a forearm with only the
// wrist. Elbow and wrist exchanged after a gap leave every distance of
// their own segments as it was (one marker each); only the shoulder-elbow
// distance across the joint tells.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "robust/body_model.hpp"
#include "robust/chain_check.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

constexpr int kFrames = 60, kMarkers = 5, kElbow = 3, kWrist = 4;

SkeletonModel arm_model() {
  MarkerSet set("arm", {"trunk", "upper_arm", "forearm"}, {-1, 0, 1}, {"shoulder", "s2", "s3", "elbow", "wrist"},
                {0, 0, 0, 1, 2});
  Positions rest(kMarkers, 3);
  rest << 0.2, 0.0, 1.4, -0.2, 0.0, 1.4, 0.0, 0.1, 1.6,  // trunk
      0.22, 0.0, 1.1,  // elbow
      0.24, 0.0, 0.85;  // wrist
  return SkeletonModel(set, rest);
}

// slot = marker; the trunk turned and moved at random, the upper arm swung
// about the shoulder and the elbow bent 0..90 degrees, 2 mm of noise.
std::vector<float> arm_take(const SkeletonModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), bend(0.0, 1.57), place(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Eigen::MatrixX3d rest = model.rest();
  const double upper = (rest.row(kElbow) - rest.row(0)).norm(), fore = (rest.row(kWrist) - rest.row(kElbow)).norm();
  std::vector<float> xyz;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d shift(place(rng), place(rng), 0.0);
    Eigen::MatrixX3d x(kMarkers, 3);
    for (int r = 0; r < 3; ++r) x.row(r) = (turn * rest.row(r).transpose() + shift).transpose();
    const Eigen::Vector3d down =
        Eigen::AngleAxisd(angle(rng) / 3.0, Eigen::Vector3d::UnitX()) * -Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d elbow = x.row(0).transpose() + upper * down;
    const Eigen::Vector3d fore_dir = Eigen::AngleAxisd(bend(rng), Eigen::Vector3d::UnitY()) * down;
    x.row(kElbow) = elbow.transpose();
    x.row(kWrist) = (elbow + fore * fore_dir).transpose();
    for (int r = 0; r < kMarkers; ++r)
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(x(r, c) + noise(rng)));
  }
  return xyz;
}

std::vector<std::int32_t> right_labels() {
  std::vector<std::int32_t> labels;
  for (int f = 0; f < kFrames; ++f)
    for (int m = 0; m < kMarkers; ++m) labels.push_back(m);
  return labels;
}

// Markers a and b hidden in frames 27..29 (xyz, right), and from frame 30
// on each came back on the other's point (labels: right, exchanged there).
void hide_then_exchange(int a, int b, std::vector<float>& xyz, std::vector<std::int32_t>& right,
                        std::vector<std::int32_t>& labels) {
  for (int f = 27; f < 30; ++f)
    for (int m : {a, b}) {
      for (int c = 0; c < 3; ++c) xyz[static_cast<size_t>((f * kMarkers + m) * 3 + c)] = std::nanf("");
      right[static_cast<size_t>(f * kMarkers + m)] = -1;
    }
  labels = right;
  for (int f = 30; f < kFrames; ++f) {
    labels[static_cast<size_t>(f * kMarkers + a)] = b;
    labels[static_cast<size_t>(f * kMarkers + b)] = a;
  }
}

// Elbow and wrist hidden in frames 27..29, and from frame 30 on each came
// back on the other's point.
TEST(RobustChainCheck, ElbowAndWristExchangedAfterAGapAreUndoneOnThatStretch) {
  const SkeletonModel model = arm_model();
  const BodyModel body(model);
  std::mt19937 rng(5);
  std::vector<float> xyz = arm_take(model, rng);
  std::vector<std::int32_t> right = right_labels(), labels;
  hide_then_exchange(kElbow, kWrist, xyz, right, labels);
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  const double tolerance = 0.012 * body.height();
  EXPECT_EQ(exchange_chain_stretches(body, take, nullptr, labels.data(), tolerance, 0.08), 1);
  EXPECT_EQ(labels, right);
  // Right labels stay as they are.
  EXPECT_EQ(exchange_chain_stretches(body, take, nullptr, labels.data(), tolerance, 0.08), 0);
  EXPECT_EQ(labels, right);
}

// Both seen throughout, but the raw tracker's trajectories end at frame 40
// and new ones begin (where the labeler exchanged the two): with the
// fragments the stretch from 40 on is judged alone; without, the whole take
// is one stretch, mostly right, and is left as it is.
TEST(RobustChainCheck, AnExchangeWhereBothStayedSeenIsFoundByTheFragments) {
  const SkeletonModel model = arm_model();
  const BodyModel body(model);
  std::mt19937 rng(6);
  std::vector<float> xyz = arm_take(model, rng);
  const std::vector<std::int32_t> right = right_labels();
  std::vector<std::int32_t> labels = right, fragments;
  for (int f = 0; f < kFrames; ++f)
    for (int m = 0; m < kMarkers; ++m) fragments.push_back(f < 40 || m < kElbow ? m : m + kMarkers);
  for (int f = 40; f < kFrames; ++f) {
    labels[static_cast<size_t>(f * kMarkers + kElbow)] = kWrist;
    labels[static_cast<size_t>(f * kMarkers + kWrist)] = kElbow;
  }
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  const double tolerance = 0.012 * body.height();
  std::vector<std::int32_t> without = labels;
  EXPECT_EQ(exchange_chain_stretches(body, take, nullptr, without.data(), tolerance, 0.08), 0);
  EXPECT_EQ(exchange_chain_stretches(body, take, fragments.data(), labels.data(), tolerance, 0.08), 1);
  EXPECT_EQ(labels, right);
}

// Two trunk markers exchanged from frame 30 on (after both were hidden):
// the chain check knows only one-marker segments; the set check undoes it
// from the distances to the shoulder marker, and leaves right labels alone.
TEST(RobustChainCheck, TwoMarkersOfOneSegmentExchangedOverAStretchAreUndone) {
  const SkeletonModel model = arm_model();
  const BodyModel body(model);
  std::mt19937 rng(7);
  std::vector<float> xyz = arm_take(model, rng);
  std::vector<std::int32_t> right = right_labels(), labels;
  hide_then_exchange(1, 2, xyz, right, labels);
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  const double tolerance = 0.012 * body.height();
  std::vector<std::int32_t> chain = labels;
  EXPECT_EQ(exchange_chain_stretches(body, take, nullptr, chain.data(), tolerance, 0.08), 0);
  // (Two of the trunk triangle's sides are equal: a rotation may fit the
  // exchanged labels better first, and the exchange pass undoes the rest.)
  EXPECT_GE(exchange_set_stretches(body, take, nullptr, labels.data(), tolerance, 0.08), 1);
  EXPECT_EQ(labels, right);
  EXPECT_EQ(exchange_set_stretches(body, take, nullptr, labels.data(), tolerance, 0.08), 0);
  EXPECT_EQ(labels, right);
}

// A rigid four-marker segment (a, b, c, d) turned and moved at random, 2 mm
// of noise, b and c hidden in frame 34; from frame 35 on the labels of
// the markers in `moved` go round (the point of moved[i] labeled
// moved[i + 1]), as after a gap. b and c differ by 2.5 cm in their
// distance to a.
struct BlockTake {
  std::vector<float> xyz;
  std::vector<std::int32_t> right, labels;
};

SkeletonModel block_model() {
  MarkerSet set("block", {"block"}, {-1}, {"a", "b", "c", "d"}, {0, 0, 0, 0});
  Positions rest(4, 3);
  rest << 0.0, 0.0, 1.0, 0.1, 0.0, 1.0, 0.0, 0.125, 1.0, 0.05, 0.05, 1.1;
  return SkeletonModel(set, rest);
}

BlockTake block_take(const SkeletonModel& model, const std::vector<int>& moved, unsigned seed) {
  std::mt19937 rng(seed);
  BlockTake out;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::MatrixX3d x = robust_test::random_rigid_pose(model.rest(), rng, 0.002, 1.0);
    for (int m = 0; m < 4; ++m) {
      const bool hidden = f == 34 && (m == 1 || m == 2);
      for (int c = 0; c < 3; ++c) out.xyz.push_back(hidden ? std::nanf("") : static_cast<float>(x(m, c)));
      out.right.push_back(hidden ? -1 : m);
      int label = hidden ? -1 : m;
      for (size_t i = 0; f >= 35 && i < moved.size(); ++i)
        if (m == moved[i]) label = moved[(i + 1) % moved.size()];
      out.labels.push_back(label);
    }
  }
  return out;
}

// Exchanged, b and c keep every distance within the length tolerance, so
// no frame votes; summed over the 25 frames the exchanged labels fit far
// better, and the sums undo it.
TEST(RobustChainCheck, AnExchangeWithinTheToleranceIsUndoneByTheStretchSums) {
  const SkeletonModel model = block_model();
  const BodyModel body(model);
  BlockTake t = block_take(model, {1, 2}, 8);
  const PointFrames take{t.xyz.data(), kFrames, 4};
  EXPECT_EQ(exchange_set_stretches(body, take, nullptr, t.labels.data(), 0.02, 0.08), 1);
  EXPECT_EQ(t.labels, t.right);
  EXPECT_EQ(exchange_set_stretches(body, take, nullptr, t.labels.data(), 0.02, 0.08), 0);
  EXPECT_EQ(t.labels, t.right);
}

// Three labels moved round (a's point labeled b, b's c, c's a): any exchange
// of two leaves one wrong, the rotation back makes all three right.
TEST(RobustChainCheck, ThreeLabelsMovedRoundOverAStretchAreTurnedBack) {
  const SkeletonModel model = block_model();
  const BodyModel body(model);
  BlockTake t = block_take(model, {0, 1, 2}, 9);
  const PointFrames take{t.xyz.data(), kFrames, 4};
  EXPECT_GE(exchange_set_stretches(body, take, nullptr, t.labels.data(), 0.02, 0.08), 1);
  EXPECT_EQ(t.labels, t.right);
}

// Labels wrong over most of the take (no gap broke the stretch) are the
// take-level checks' to judge: the stretch check leaves them.
TEST(RobustChainCheck, AStretchOverMostOfTheTakeIsLeftToTheTakeLevelChecks) {
  const SkeletonModel model = block_model();
  const BodyModel body(model);
  BlockTake t = block_take(model, {1, 2}, 10);
  for (int f = 0; f < 35; ++f)
    for (int m = 1; m <= 2; ++m) {
      std::int32_t& l = t.labels[static_cast<size_t>(f * 4 + m)];
      if (l >= 0) l = 3 - m;  // exchanged from the start too: frames 0-33 and 35-59
    }
  const std::vector<std::int32_t> before = t.labels;
  const PointFrames take{t.xyz.data(), kFrames, 4};
  // Frames 0-33 (34 of 60) are one stretch, frames 35-59 another: the first
  // is over half the take, the second is not.
  EXPECT_EQ(exchange_set_stretches(body, take, nullptr, t.labels.data(), 0.02, 0.08), 1);
  for (int f = 0; f < 34; ++f)
    EXPECT_EQ(t.labels[static_cast<size_t>(f * 4 + 1)], before[static_cast<size_t>(f * 4 + 1)]);
  for (int f = 35; f < kFrames; ++f) EXPECT_EQ(t.labels[static_cast<size_t>(f * 4 + 1)], 1);
}

// A foot of two markers below a shank: b1 and b2 are 1.6 cm apart in their
// distance to the shank's marker s3 (the foot's link marker, across the
// ankle), less than that distance may vary by the tolerance, so no frame
// votes, and the foot has no third marker for the sums. The subject's
// measured geometry shows the distance steady (2 mm spread): with it the
// sums undo the exchange; without it the labels stay.
TEST(RobustChainCheck, ASteadyJointDistanceCountsInTheSumsWhenMeasured) {
  MarkerSet set("leg", {"shank", "foot"}, {-1, 0}, {"s1", "s2", "s3", "b1", "b2"}, {0, 0, 0, 1, 1});
  Positions rest(5, 3);
  rest << 0.0, 0.0, 0.5, 0.1, 0.0, 0.45, 0.0, 0.05, 0.12,  // shank
      0.1, 0.0, 0.0, -0.05, 0.12, 0.0;  // foot
  const SkeletonModel model(set, rest);
  const BodyModel body(model);
  const int foot = body.fit_set_of_marker()[3];
  ASSERT_GE(foot, 0);
  const FitSet& fs = body.fit_sets()[static_cast<size_t>(foot)];
  ASSERT_EQ(fs.markers.size(), 3u);
  ASSERT_EQ(fs.markers[2], 2);  // s3 is the link marker
  BodyModel measured = body;
  Eigen::MatrixXd spread = Eigen::MatrixXd::Zero(3, 3);
  for (int i = 0; i < 2; ++i) spread(i, 2) = spread(2, i) = 0.002;
  measured.set_geometry(static_cast<size_t>(foot), fs.shape, fs.lengths, spread);

  std::mt19937 rng(14);
  std::vector<float> xyz;
  std::vector<std::int32_t> right, labels;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::MatrixX3d x = robust_test::random_rigid_pose(rest, rng, 0.001, 1.0);
    for (int m = 0; m < 5; ++m) {
      const bool hidden = f == 34 && m >= 3;
      for (int c = 0; c < 3; ++c) xyz.push_back(hidden ? std::nanf("") : static_cast<float>(x(m, c)));
      right.push_back(hidden ? -1 : m);
      labels.push_back(hidden ? -1 : f >= 35 && m >= 3 ? 7 - m : m);
    }
  }
  const PointFrames take{xyz.data(), kFrames, 5};
  std::vector<std::int32_t> without = labels;
  EXPECT_EQ(exchange_set_stretches(body, take, nullptr, without.data(), 0.02, 0.08), 0);
  EXPECT_EQ(without, labels);
  EXPECT_EQ(exchange_set_stretches(body, take, nullptr, labels.data(), 0.02, 0.08, &measured), 1);
  EXPECT_EQ(labels, right);
}

}  // namespace
}  // namespace mocaplabel::robust
