// The witness check: a forearm with two wrist markers, which its own
// distance cannot tell apart, and the elbow marker of the upper arm, a
// different distance from each. The labels of the two exchanged over a
// stretch, or one on the other's point with its own point free, are undone
// when the take shows the difference the template's way elsewhere; left
// alone when the take mostly shows it the other way, or when the difference
// turns over with the pose.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "mocaplabel/robust/body_model.hpp"
#include "mocaplabel/robust/witness_check.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"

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
      elbow.x(), elbow.y(), elbow.z(),                  // upper arm
      0.20, 0.03, 0.85, 0.26, -0.03, 0.87;              // forearm: 1.7 cm nearer the joint laterally
  return SkeletonModel(set, rest);
}

// slot = marker: the body turned and moved at random; the forearm bent
// about the elbow joint by up to `bend` radians and turned about its own
// axis by twist(frame) radians; 2 mm of noise.
template <class Twist>
std::vector<float> forearm_take(const SkeletonModel& model, double bend_max, Twist twist, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), bend(0.0, bend_max), place(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Eigen::MatrixX3d rest = model.rest();
  const Eigen::Vector3d axis = (0.5 * (rest.row(kMed) + rest.row(kLat)).transpose() - kJoint).normalized();
  std::vector<float> xyz;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::Matrix3d forearm = Eigen::AngleAxisd(bend(rng), Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                    Eigen::AngleAxisd(twist(f), axis).toRotationMatrix();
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
    for (int f = from; f < to; ++f) std::swap(labels[static_cast<size_t>(f * kMarkers + kMed)],
                                              labels[static_cast<size_t>(f * kMarkers + kLat)]);
  }
};

TEST(RobustWitnessCheck, WristMarkersExchangedOverAStretchAreUndoneByTheElbow) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d::Zero());
  const BodyModel body(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> twist(-0.5, 0.5);
  const std::vector<float> xyz = forearm_take(model, 1.57, [&](int) { return twist(rng); }, rng);
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  const double tolerance = 0.012 * body.height();
  Labels x({40, 60}, 40, 60);
  EXPECT_EQ(exchange_witnessed_stretches(body, take, x.fragments.data(), x.labels.data(), tolerance), 1);
  EXPECT_EQ(x.labels, x.right);
  // Right labels stay as they are.
  EXPECT_EQ(exchange_witnessed_stretches(body, take, x.fragments.data(), x.labels.data(), tolerance), 0);
  EXPECT_EQ(x.labels, x.right);
}

// From frame 40 to 59 the medial marker's label on the lateral marker's
// point and the medial point unlabeled (a label back after a gap on its
// mate's point): the unlabeled point at the pair's distance stands in for
// the medial marker, and the elbow shows the two the other way round.
TEST(RobustWitnessCheck, ALabelOnItsMatesPointMovesToTheFreePoint) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d::Zero());
  const BodyModel body(model);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> twist(-0.5, 0.5);
  const std::vector<float> xyz = forearm_take(model, 1.57, [&](int) { return twist(rng); }, rng);
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  Labels x({40, 60}, 0, 0);
  for (int f = 40; f < 60; ++f) {
    x.labels[static_cast<size_t>(f * kMarkers + kLat)] = kMed;
    x.labels[static_cast<size_t>(f * kMarkers + kMed)] = -1;
  }
  EXPECT_EQ(exchange_witnessed_stretches(body, take, x.fragments.data(), x.labels.data(), 0.012 * body.height()), 1);
  EXPECT_EQ(x.labels, x.right);
}

// From frame 20 on exchanged: the take shows the difference the other way
// round from the template in more than two thirds of its frames, so the
// template's sign is no witness (a template of another marker placement).
TEST(RobustWitnessCheck, ATakeMostlyTheOtherWayRoundIsLeftAlone) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d::Zero());
  const BodyModel body(model);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> twist(-0.5, 0.5);
  const std::vector<float> xyz = forearm_take(model, 1.57, [&](int) { return twist(rng); }, rng);
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  Labels x({20}, 20, kFrames);
  const std::vector<std::int32_t> before = x.labels;
  EXPECT_EQ(exchange_witnessed_stretches(body, take, x.fragments.data(), x.labels.data(), 0.012 * body.height()), 0);
  EXPECT_EQ(x.labels, before);
}

// The elbow marker 8 cm off the joint: turned 1 rad about its axis one way
// the forearm puts the lateral wrist marker 1 cm farther from it than the
// medial one (as the template), turned half a radian the other way 0.9 cm
// nearer, as if exchanged. Turned that other way in frames 10-19, 40-49 and 70-79, where the trajectories
// of 40-49 begin and end there: the right labels there look exchanged, but
// the difference turns over along the trajectories too, so it is no witness.
TEST(RobustWitnessCheck, ADifferenceThatTurnsOverWithThePoseIsNoWitness) {
  const SkeletonModel model = forearm_model(Eigen::Vector3d(0.0, 0.08, 0.0));
  const BodyModel body(model);
  std::mt19937 rng(9);
  const std::vector<float> xyz = forearm_take(model, 0.1, [](int f) { return (f / 10) % 3 == 1 ? -0.5 : 1.0; }, rng);
  const PointFrames take{xyz.data(), kFrames, kMarkers};
  Labels x({40, 50}, 0, 0);
  EXPECT_EQ(exchange_witnessed_stretches(body, take, x.fragments.data(), x.labels.data(), 0.012 * body.height()), 0);
  EXPECT_EQ(x.labels, x.right);
}

}  // namespace
}  // namespace mocaplabel::robust
