// The witness check: a forearm with two wrist markers, which its own
// distance cannot tell apart, and the elbow marker of the upper arm, a
// different distance from each. The labels of the two exchanged over a
// stretch, or one on the other's point with its own point free, are undone
// when the take shows the difference the template's way elsewhere; left
// alone when the take mostly shows it the other way, when the difference
// turns over along the trajectories, or when the distances follow the pose.
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "robust/body_model.hpp"
#include "robust/witness_check.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

constexpr int kFrames = 90, kMarkers = 6, kElbow = 3, kMed = 4, kLat = 5;
const Eigen::Vector3d kJoint(0.22, 0.0, 1.1);

// elbow_offset: where the elbow marker sits from the elbow joint.
SkeletonModel forearm_model(const Eigen::Vector3d& elbow_offset) {
  MarkerSet set("forearm", {"trunk", "upper_arm", "forearm"}, {-1, 0, 1},
                {"shoulder", "s2", "s3", "elbow", "wrist_med", "wrist_lat"}, {0, 0, 0, 1, 2, 2});
  Positions rest(kMarkers, 3);
  const Eigen::Vector3d elbow = kJoint + elbow_offset;
  rest << 0.2, 0.0, 1.4, -0.2, 0.0, 1.4, 0.0, 0.1, 1.6,  // trunk
      elbow.x(), elbow.y(), elbow.z(),  // upper arm
      0.20, 0.03, 0.85, 0.26, -0.03, 0.87;  // forearm: 1.7 cm nearer the joint laterally
  return SkeletonModel(set, rest);
}

// slot = marker: the body turned and moved at random; the forearm bent
// about the elbow joint and turned about its own axis by pose(frame) =
// (bend, twist) radians; 1 mm of noise (the figure is 0.75 m tall, so its
// steady distances must stay within 4.5 mm).
template <class Pose>
std::vector<float> forearm_take(const SkeletonModel& model, Pose pose, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), place(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.001);
  const Eigen::MatrixX3d rest = model.rest();
  const Eigen::Vector3d axis = (0.5 * (rest.row(kMed) + rest.row(kLat)).transpose() - kJoint).normalized();
  std::vector<float> xyz;
  for (int f = 0; f < kFrames; ++f) {
    const auto [bend, twist] = pose(f);
    const Eigen::Matrix3d forearm = Eigen::AngleAxisd(bend, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                    Eigen::AngleAxisd(twist, axis).toRotationMatrix();
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d shift(place(rng), place(rng), 0.0);
    for (int r = 0; r < kMarkers; ++r) {
      Eigen::Vector3d x = rest.row(r).transpose();
      if (r == kMed || r == kLat) x = kJoint + forearm * (x - kJoint);
      x = turn * x + shift;
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(x[c] + noise(rng)));
    }
  }
  return xyz;
}

// Bent by up to 90 degrees and turned by up to half a radian either way, at random.
std::vector<float> random_forearm_take(const SkeletonModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> bend(0.0, 1.57), twist(-0.5, 0.5);
  return forearm_take(model, [&](int) { return std::pair{bend(rng), twist(rng)}; }, rng);
}

struct Labels {
  std::vector<std::int32_t> right, labels, fragments;
  // Trajectories of the two wrist markers end at each of `cuts` and new
  // ones begin; their labels are exchanged in frames [from, to).
  Labels(const std::vector<int>& cuts, int from, int to) {
    for (int f = 0; f < kFrames; ++f) {
      int piece = 0;
      for (int c : cuts) piece += f >= c;
      for (int m = 0; m < kMarkers; ++m) {
        right.push_back(m);
        fragments.push_back(m < kMed ? m : kMarkers * (1 + piece) + m);
      }
    }
    labels = right;
    for (int f = from; f < to; ++f)
      std::swap(labels[static_cast<size_t>(f * kMarkers + kMed)], labels[static_cast<size_t>(f * kMarkers + kLat)]);
  }
};

// The check on a take of the forearm with the labels and fragments of x, at
// the labeler's length tolerance for the figure's height.
int check(const SkeletonModel& model, const std::vector<float>& xyz, Labels& x) {
  const BodyModel body(model);
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  return exchange_witnessed_stretches(body, take, x.fragments.data(), x.labels.data(), 0.012 * body.height());
}

TEST(RobustWitnessCheck, WristMarkersExchangedOverAStretchAreUndoneByTheElbow) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d::Zero());
  std::mt19937 rng(7);
  const std::vector<float> xyz = random_forearm_take(model, rng);
  Labels x({40, 60}, 40, 60);
  EXPECT_EQ(check(model, xyz, x), 1);
  EXPECT_EQ(x.labels, x.right);
  // Right labels stay as they are.
  EXPECT_EQ(check(model, xyz, x), 0);
  EXPECT_EQ(x.labels, x.right);
}

// From frame 40 to 59 the medial marker's label on the lateral marker's
// point and the medial point unlabeled (a label back after a gap on its
// mate's point): the unlabeled point at the pair's distance stands in for
// the medial marker, and the elbow shows the two the other way round.
TEST(RobustWitnessCheck, ALabelOnItsMatesPointMovesToTheFreePoint) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d::Zero());
  std::mt19937 rng(10);
  const std::vector<float> xyz = random_forearm_take(model, rng);
  Labels x({40, 60}, 0, 0);
  for (int f = 40; f < 60; ++f) {
    x.labels[static_cast<size_t>(f * kMarkers + kLat)] = kMed;
    x.labels[static_cast<size_t>(f * kMarkers + kMed)] = -1;
  }
  EXPECT_EQ(check(model, xyz, x), 1);
  EXPECT_EQ(x.labels, x.right);
}

// From frame 20 on exchanged: the take shows the difference the other way
// round from the template in more than two thirds of its frames, so the
// template's sign is no witness (a template of another marker placement).
TEST(RobustWitnessCheck, ATakeMostlyTheOtherWayRoundIsLeftAlone) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d::Zero());
  std::mt19937 rng(8);
  const std::vector<float> xyz = random_forearm_take(model, rng);
  Labels x({20}, 20, kFrames);
  const std::vector<std::int32_t> before = x.labels;
  EXPECT_EQ(check(model, xyz, x), 0);
  EXPECT_EQ(x.labels, before);
}

// The elbow marker 8 cm off the joint's axis: at rest the lateral wrist
// marker is 5 mm farther from it than the medial one, turned 0.4 rad about
// the forearm 3.5 mm nearer, as if exchanged; its distances change by 4 mm
// only. Turned so in frames 10-19, 40-49 and 70-79, where the trajectories
// of 40-49 begin and end there: the right labels there look exchanged, but
// the difference also turns over along the trajectories, so it is no witness.
TEST(RobustWitnessCheck, ADifferenceThatTurnsOverAlongTheTrajectoriesIsNoWitness) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d(-0.08, 0.01, 0.0));
  std::mt19937 rng(9);
  const std::vector<float> xyz =
      forearm_take(model, [](int f) { return std::pair{0.0, (f / 10) % 3 == 1 ? 0.4 : 0.0}; }, rng);
  Labels x({40, 50}, 0, 0);
  EXPECT_EQ(check(model, xyz, x), 0);
  EXPECT_EQ(x.labels, x.right);
}

// The elbow marker off the flexion axis: bent 0-0.8 rad the lateral wrist
// marker is 1.5 cm farther from it (as the template), bent 1.5 rad 1.3 cm
// nearer, in frames 10-19, 40-49 and 70-79, each a trajectory of its own:
// the sign turns over only where the trajectories change, as a labeling
// error would, but the distances follow the bend (1.6 cm spread), so the
// marker is no witness.
TEST(RobustWitnessCheck, AMarkerWhoseDistancesFollowThePoseIsNoWitness) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d(-0.08, 0.04, -0.04));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> bend(0.0, 0.8);
  const std::vector<float> xyz =
      forearm_take(model, [&](int f) { return std::pair{(f / 10) % 3 == 1 ? 1.5 : bend(rng), 0.0}; }, rng);
  Labels x({10, 20, 40, 50, 70, 80}, 0, 0);
  EXPECT_EQ(check(model, xyz, x), 0);
  EXPECT_EQ(x.labels, x.right);
}

// The stick figure turned and moved at random, every frame rigid: its left
// arm's two markers exchanged over the whole take (as a start from a
// template of another build can leave them) are undone, as the torso's three
// markers are each nearer one of the two by 10-25 cm in every frame; right
// labels stay.
TEST(RobustWitnessCheck, APairExchangedOverTheWholeTakeIsUndoneByItsWitnesses) {
  const SkeletonModel model = robust_test::figure();
  const BodyModel body(model);
  const int markers = model.marker_count(), frames = 60, al1 = 15, al2 = 16;
  std::mt19937 rng(12);
  std::vector<float> xyz;
  for (int f = 0; f < frames; ++f) {
    const Eigen::MatrixX3d x = robust_test::random_rigid_pose(model.rest(), rng, 0.001, 2.0);
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(x(r, c)));
  }
  const PointFrames take{xyz.data(), frames, markers};
  std::vector<std::int32_t> right, fragments;
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < markers; ++m) right.push_back(m), fragments.push_back(m);
  std::vector<std::int32_t> labels = right;
  for (int f = 0; f < frames; ++f)
    std::swap(labels[static_cast<size_t>(f * markers + al1)], labels[static_cast<size_t>(f * markers + al2)]);
  const double tolerance = 0.012 * body.height();
  EXPECT_EQ(exchange_witnessed_stretches(body, take, fragments.data(), labels.data(), tolerance), 1);
  EXPECT_EQ(labels, right);
  EXPECT_EQ(exchange_witnessed_stretches(body, take, fragments.data(), labels.data(), tolerance), 0);
  EXPECT_EQ(labels, right);
}

}  // namespace
}  // namespace mocaplabel::robust
