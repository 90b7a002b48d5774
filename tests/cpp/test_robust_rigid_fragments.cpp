// Learning markers from fragments that keep their distances (rigid_fragments)
// on a pelvis with one leg: a shank (one marker and the ankle) swinging about
// the hip and a foot (heel, toe) fixed to it, so the heel keeps its distances
// up the shank as well as the ankle does.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "robust/body_model.hpp"
#include "robust/rigid_fragments.hpp"

namespace mocaplabel::robust {
namespace {

enum Marker { p1, p2, p3, s1, ank, heel, toe, kMarkers };
constexpr Index kFrames = 120;
constexpr Index kSlots = kMarkers + 1;  // one slot per marker and one for a stray point

// back_lift raises p3 on the template only: a marker the template places
// elsewhere on the segment than the subject wears it.
SkeletonModel leg(double back_lift = 0.0) {
  MarkerSet set("leg", {"pelvis", "shank", "foot"}, {-1, 0, 1}, {"p1", "p2", "p3", "s1", "ank", "heel", "toe"},
                {0, 0, 0, 1, 1, 2, 2});
  Positions rest(kMarkers, 3);
  rest << 0.1, 0.05, 1.0, -0.1, 0.05, 1.0, 0.0, -0.1, 1.05,  // pelvis
      0.1, 0.03, 0.6, 0.12, 0.0, 0.1,  // shank
      0.1, -0.07, 0.05, 0.1, 0.15, 0.03;  // foot
  rest(p3, 2) += back_lift;
  return SkeletonModel(set, rest);
}

struct Take {
  std::vector<float> xyz;
  std::vector<std::int32_t> fragments;
  std::vector<std::int32_t> labels;
  std::vector<float> confidence;
  PointFrames view() const { return {xyz.data(), kFrames, kSlots}; }
};

// The leg swings about an axis through p1 (so every distance to p1 stays
// too) by up to `swing` radians while the body turns and walks; slot =
// marker, fragment = slot. The stray slot holds a point riding 4 cm beside
// the ankle for 12 frames.
Take walking(const SkeletonModel& model, double swing = 0.6) {
  Take t;
  t.xyz.assign(static_cast<size_t>(kFrames * kSlots * 3), std::nanf(""));
  t.fragments.assign(static_cast<size_t>(kFrames * kSlots), -1);
  const Eigen::Vector3d hip = model.rest().row(p1).transpose();
  for (Index f = 0; f < kFrames; ++f) {
    const double phase = 0.1 * static_cast<double>(f);
    const Eigen::Matrix3d bend =
        Eigen::AngleAxisd(swing * std::sin(phase), Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(0.01 * static_cast<double>(f), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d walk(0.0, 0.02 * static_cast<double>(f), 0.0);
    for (int m = 0; m < kMarkers; ++m) {
      Eigen::Vector3d x = model.rest().row(m).transpose();
      if (m >= s1) x = hip + bend * (x - hip);
      x = turn * x + walk;
      for (int k = 0; k < 3; ++k) t.xyz[static_cast<size_t>((f * kSlots + m) * 3 + k)] = static_cast<float>(x[k]);
      t.fragments[static_cast<size_t>(f * kSlots + m)] = m;
    }
    if (f >= 50 && f < 62) {
      for (int k = 0; k < 3; ++k) {
        const float a = t.xyz[static_cast<size_t>((f * kSlots + ank) * 3 + k)];
        t.xyz[static_cast<size_t>((f * kSlots + kMarkers) * 3 + k)] = a + (k == 1 ? 0.04f : 0.0f);
      }
      t.fragments[static_cast<size_t>(f * kSlots + kMarkers)] = 100;
    }
  }
  t.labels.assign(static_cast<size_t>(kFrames * kSlots), -1);
  t.confidence.assign(static_cast<size_t>(kFrames * kSlots), 0.0f);
  for (Index f = 0; f < kFrames; ++f)
    for (int m = 0; m < kMarkers; ++m) t.labels[static_cast<size_t>(f * kSlots + m)] = m;
  std::fill(t.confidence.begin(), t.confidence.end(), 1.0f);
  return t;
}

int adopt(const BodyModel& body, Take& t) {
  RigidFragmentOptions options;
  options.tolerance = 0.012 * body.height();
  const PointFrames view = t.view();
  return adopt_rigid_fragments(body, view, t.fragments.data(), options, t.labels.data(), t.confidence.data());
}

TEST(RobustRigidFragments, RightLabelsAndAShortStrayPointAreLeftAlone) {
  const SkeletonModel model = leg();
  const BodyModel body(model);
  Take t = walking(model);
  const auto before = t.labels;
  EXPECT_EQ(adopt(body, t), 0);
  EXPECT_EQ(t.labels, before);
}

TEST(RobustRigidFragments, AnUnlabeledMarkerTakesItsFreeFragment) {
  const SkeletonModel model = leg();
  const BodyModel body(model);
  Take t = walking(model);
  for (Index f = 0; f < kFrames; ++f) t.labels[static_cast<size_t>(f * kSlots + toe)] = -1;
  EXPECT_EQ(adopt(body, t), 1);
  for (Index f = 0; f < kFrames; ++f) EXPECT_EQ(t.labels[static_cast<size_t>(f * kSlots + toe)], toe) << f;
}

// The ankle's label on the heel point keeps its distances up the shank, the
// heel is unlabeled and the ankle point free: the heel must not take the
// ankle point (the three labels stay turned round); the exchange puts both right.
TEST(RobustRigidFragments, ALabelOnItsMatesPointIsExchangedBack) {
  const SkeletonModel model = leg();
  const BodyModel body(model);
  Take t = walking(model);
  for (Index f = 0; f < kFrames; ++f) {
    t.labels[static_cast<size_t>(f * kSlots + heel)] = ank;
    t.labels[static_cast<size_t>(f * kSlots + ank)] = -1;
  }
  EXPECT_EQ(adopt(body, t), 1);
  for (Index f = 0; f < kFrames; ++f) {
    EXPECT_EQ(t.labels[static_cast<size_t>(f * kSlots + ank)], ank) << f;
    EXPECT_EQ(t.labels[static_cast<size_t>(f * kSlots + heel)], heel) << f;
  }
}

// p3 sits 45 cm higher on the template, so its distances to p1 and p2 are a
// third of the template's; its point is free and moves rigidly with them.
TEST(RobustRigidFragments, AMarkerPlacedElsewhereTakesThePointThatMovesWithItsSegment) {
  const SkeletonModel subject = leg(), templ = leg(0.45);
  const BodyModel body(templ);
  Take t = walking(subject);
  for (Index f = 0; f < kFrames; ++f) t.labels[static_cast<size_t>(f * kSlots + p3)] = -1;
  EXPECT_EQ(adopt(body, t), 1);
  for (Index f = 0; f < kFrames; ++f) EXPECT_EQ(t.labels[static_cast<size_t>(f * kSlots + p3)], p3) << f;
}

// The leg held still against the pelvis: the toe's label on the p3 point
// keeps every distance, so nothing breaks; p3 has no label and the toe point
// is free. Moving the toe to its own point frees p3's.
TEST(RobustRigidFragments, AMarkerOnAnotherMarkersPointMovesToItsOwnFreeFragment) {
  const SkeletonModel model = leg();
  const BodyModel body(model);
  Take t = walking(model, 0.0);
  for (Index f = 0; f < kFrames; ++f) {
    t.labels[static_cast<size_t>(f * kSlots + p3)] = toe;
    t.labels[static_cast<size_t>(f * kSlots + toe)] = -1;
  }
  EXPECT_EQ(adopt(body, t), 1);
  for (Index f = 0; f < kFrames; ++f) {
    EXPECT_EQ(t.labels[static_cast<size_t>(f * kSlots + p3)], p3) << f;
    EXPECT_EQ(t.labels[static_cast<size_t>(f * kSlots + toe)], toe) << f;
  }
}

// A pelvis whose p3 carries the swinging shank (so p3's distances down the
// shank break and only its own segment vouches for it) and a one-marker
// tail hanging from p2 that the subject does not wear, placed on the
// template 1.3 times as far from p2 as the subject's p3 is. p3 has no label:
// its point keeps the tail's one distance too, but it is p3's, which fits
// it closer.
TEST(RobustRigidFragments, AFragmentGoesToTheUnlabeledMarkerThatFitsItClosest) {
  MarkerSet set("hip", {"pelvis", "shank", "tail"}, {-1, 0, 0}, {"p1", "p2", "p3", "s1", "ank", "t1"},
                {0, 0, 0, 1, 1, 2});
  Positions rest(6, 3);
  rest << 0.1, 0.05, 1.0, -0.1, 0.05, 1.0, 0.08, -0.1, 0.95,  // pelvis
      0.09, -0.08, 0.6, 0.1, 0.0, 0.1,  // shank
      0.0, 0.0, 0.0;  // tail, below
  const Eigen::RowVector3d p2_to_p3 = rest.row(2) - rest.row(1);
  rest.row(5) = rest.row(1) + Eigen::RowVector3d(-1.3 * p2_to_p3.norm(), 0.0, 0.0);
  const SkeletonModel model(set, rest);
  const BodyModel body(model);
  ASSERT_EQ(model.marker_parents()[3], 2);  // the shank hangs from p3
  ASSERT_EQ(model.marker_parents()[5], 1);  // the tail from p2

  constexpr Index slots = 5, frames = 120;  // the tail is never seen
  Take t;
  t.xyz.assign(static_cast<size_t>(frames * slots * 3), 0.0f);
  t.fragments.assign(static_cast<size_t>(frames * slots), -1);
  t.labels.assign(static_cast<size_t>(frames * slots), -1);
  t.confidence.assign(static_cast<size_t>(frames * slots), 0.0f);
  const Eigen::Vector3d hip(0.1, 0.0, 1.0);
  for (Index f = 0; f < frames; ++f) {
    const Eigen::Matrix3d bend =
        Eigen::AngleAxisd(0.6 * std::sin(0.1 * static_cast<double>(f)), Eigen::Vector3d::UnitX()).toRotationMatrix();
    for (int m = 0; m < slots; ++m) {
      Eigen::Vector3d x = rest.row(m).transpose();
      if (m >= 3) x = hip + bend * (x - hip);
      x += Eigen::Vector3d(0.0, 0.02 * static_cast<double>(f), 0.0);
      const size_t cell = static_cast<size_t>(f * slots + m);
      for (int k = 0; k < 3; ++k) t.xyz[cell * 3 + static_cast<size_t>(k)] = static_cast<float>(x[k]);
      t.fragments[cell] = m;
      if (m != 2) t.labels[cell] = m, t.confidence[cell] = 1.0f;
    }
  }
  RigidFragmentOptions options;
  options.tolerance = 0.012 * body.height();
  const PointFrames view{t.xyz.data(), frames, slots};
  EXPECT_EQ(adopt_rigid_fragments(body, view, t.fragments.data(), options, t.labels.data(), t.confidence.data()), 1);
  for (Index f = 0; f < frames; ++f) EXPECT_EQ(t.labels[static_cast<size_t>(f * slots + 2)], 2) << f;
}

}  // namespace
}  // namespace mocaplabel::robust
