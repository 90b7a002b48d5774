// The witness check: a forearm with two wrist markers, which its own
// distance cannot tell apart, and the elbow marker of the upper arm, a
// different distance from each. The labels of the two exchanged over a
// stretch, or one on the other's point with its own point free, are undone
// when the take shows the difference the template's way elsewhere; left
// alone when the take mostly shows it the other way, when the difference
// turns over along the trajectories, or when the distances follow the pose.
// On the stick figure: a pair exchanged over the whole take, a head labeled
// round in a cycle, and a swinging arm's pair exchanged over a stretch,
// told by differences that follow the pose but stay large.
#include <algorithm>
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

// The stick figure's frames, each turned and moved at random; `pose` may
// move markers of the rest shape first (a limb swinging). One fragment per
// marker, new ones from each of `cuts` for the markers in `cut`.
struct FigureTake {
  SkeletonModel model = robust_test::figure();
  int markers = model.marker_count(), frames = 60;
  std::vector<float> xyz;
  std::vector<std::int32_t> right, fragments;
  template <class Pose>
  FigureTake(std::mt19937& rng, Pose pose, const std::vector<int>& cut, const std::vector<int>& cuts) {
    for (int f = 0; f < frames; ++f) {
      const Eigen::MatrixX3d x = robust_test::random_rigid_pose(pose(model.rest(), f), rng, 0.001, 2.0);
      for (Eigen::Index r = 0; r < x.rows(); ++r)
        for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(x(r, c)));
      int piece = 0;
      for (int c : cuts) piece += f >= c;
      for (int m = 0; m < markers; ++m) {
        right.push_back(m);
        const bool is_cut = std::find(cut.begin(), cut.end(), m) != cut.end();
        fragments.push_back(is_cut ? markers * (1 + piece) + m : m);
      }
    }
  }
  int check(std::vector<std::int32_t>& labels) const {
    const BodyModel body(model);
    const PointFrames take{xyz.data(), frames, markers};
    return exchange_witnessed_stretches(body, take, fragments.data(), labels.data(), 0.012 * body.height());
  }
};

// The stick figure turned and moved at random, every frame rigid: its left
// arm's two markers exchanged over the whole take (as a start from a
// template of another build can leave them) are undone, as the torso's three
// markers are each nearer one of the two by 10-25 cm in every frame; right
// labels stay.
TEST(RobustWitnessCheck, APairExchangedOverTheWholeTakeIsUndoneByItsWitnesses) {
  std::mt19937 rng(12);
  const FigureTake t(rng, [](const Eigen::MatrixX3d& rest, int) { return rest; }, {}, {});
  const int al1 = 15, al2 = 16;
  std::vector<std::int32_t> labels = t.right;
  for (int f = 0; f < t.frames; ++f)
    std::swap(labels[static_cast<size_t>(f * t.markers + al1)], labels[static_cast<size_t>(f * t.markers + al2)]);
  EXPECT_EQ(t.check(labels), 1);
  EXPECT_EQ(labels, t.right);
  EXPECT_EQ(t.check(labels), 0);
  EXPECT_EQ(labels, t.right);
}

// The head's three markers labeled round in a cycle over the whole take
// (each on the next one's point: a turn of the triangle in its plane, which
// no mirror check sees and a template of another subject's head can prefer):
// two exchanges undo it, as the torso's markers tell every two of the three
// apart by centimetres.
TEST(RobustWitnessCheck, AHeadLabeledRoundInACycleIsUndone) {
  std::mt19937 rng(13);
  const FigureTake t(rng, [](const Eigen::MatrixX3d& rest, int) { return rest; }, {}, {});
  const int h1 = 6, h2 = 7, h3 = 8;
  std::vector<std::int32_t> labels = t.right;
  for (int f = 0; f < t.frames; ++f) {
    labels[static_cast<size_t>(f * t.markers + h1)] = h2;
    labels[static_cast<size_t>(f * t.markers + h2)] = h3;
    labels[static_cast<size_t>(f * t.markers + h3)] = h1;
  }
  EXPECT_GE(t.check(labels), 2);
  EXPECT_EQ(labels, t.right);
}

// The left arm swinging 1.2 rad either way about its shoulder, at random:
// its distances to the torso markers change by centimetres, so no torso
// marker is a steady witness, but the arm's upper marker stays centimetres
// nearer each of them than its lower one. Its two labels exchanged over a
// stretch of their own trajectories (frames 20-39) are undone there.
TEST(RobustWitnessCheck, APairExchangedOverAStretchIsUndoneByLargeDifferencesThatFollowThePose) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> swing(-1.2, 1.2);
  const int al1 = 15, al2 = 16;
  const Eigen::Vector3d shoulder(-0.22, 0.0, 1.4);
  const FigureTake t(rng,
                     [&](Eigen::MatrixX3d rest, int) {
                       const Eigen::Matrix3d turn =
                           Eigen::AngleAxisd(swing(rng), Eigen::Vector3d::UnitX()).toRotationMatrix();
                       for (int m : {al1, al2})
                         rest.row(m) = (shoulder + turn * (rest.row(m).transpose() - shoulder)).transpose();
                       return rest;
                     },
                     {al1, al2}, {20, 40});
  std::vector<std::int32_t> labels = t.right;
  for (int f = 20; f < 40; ++f)
    std::swap(labels[static_cast<size_t>(f * t.markers + al1)], labels[static_cast<size_t>(f * t.markers + al2)]);
  EXPECT_EQ(t.check(labels), 1);
  EXPECT_EQ(labels, t.right);
  EXPECT_EQ(t.check(labels), 0);
  EXPECT_EQ(labels, t.right);
}

}  // namespace
}  // namespace mocaplabel::robust
