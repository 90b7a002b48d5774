// Distances across a joint vary with the joint's angle: the subject's
// geometry measures how far (FitSet::spread, Neighbour::spread), so the
// structure search gates them by what the take shows; distances within a
// rigid segment keep no spread.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "mocaplabel/core/corrections.hpp"
#include "robust/body_model.hpp"
#include "robust/subject_geometry.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

using robust_test::figure;

TEST(RobustJointSpread, MeasuredAcrossTheHipOnly) {
  const SkeletonModel model = figure();
  BodyModel body(model);
  const Index frames = 60, points = model.marker_count();
  const Eigen::MatrixX3d rest = model.rest();
  // The right thigh (tr1..tr3, markers 12-14) flexes about the hip by up to
  // 70 degrees; everything else stands still.
  const Eigen::Vector3d hip(0.1, 0.0, 0.9);
  std::vector<float> xyz(static_cast<size_t>(frames * points * 3));
  std::vector<std::int32_t> labels(static_cast<size_t>(frames * points));
  std::vector<float> conf(labels.size(), 1.0f);
  for (Index f = 0; f < frames; ++f) {
    const double angle = 1.22 * static_cast<double>(f) / static_cast<double>(frames - 1);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
    for (Index m = 0; m < points; ++m) {
      Eigen::Vector3d x = rest.row(m).transpose();
      if (m >= 12 && m <= 14) x = hip + r * (x - hip);
      for (int k = 0; k < 3; ++k) xyz[static_cast<size_t>((f * points + m) * 3 + k)] = static_cast<float>(x[k]);
      labels[static_cast<size_t>(f * points + m)] = static_cast<std::int32_t>(m);
    }
  }
  measure_subject_geometry(body, PointFrames{xyz.data(), frames, points}, labels.data(), conf.data(), 0.5f);
  const FitSet* thigh = nullptr;
  for (const auto& s : body.fit_sets())
    if (s.markers.front() == 12) thigh = &s;
  ASSERT_NE(thigh, nullptr);
  ASSERT_EQ(thigh->markers.size(), 4u);  // tr1..tr3 and the pelvis marker at the hip
  const int parent = thigh->markers.back();
  bool saw_joint = false;
  for (const auto& n : body.neighbours()[12]) {
    if (n.marker == parent) {
      // Against the distances the frames really show about their median.
      std::vector<double> off;
      for (Index f = 0; f < frames; ++f) {
        const float* a = &xyz[static_cast<size_t>((f * points + 12) * 3)];
        const float* b = &xyz[static_cast<size_t>((f * points + parent) * 3)];
        off.push_back(std::sqrt(std::pow(a[0] - b[0], 2) + std::pow(a[1] - b[1], 2) + std::pow(a[2] - b[2], 2)));
      }
      std::vector<double> sorted = off;
      std::sort(sorted.begin(), sorted.end());
      const double med = sorted[sorted.size() / 2];
      for (double& d : off) d = std::abs(d - med);
      std::sort(off.begin(), off.end());
      EXPECT_TRUE(n.across_joint);
      EXPECT_GT(n.spread, 0.02);
      EXPECT_GE(n.spread, off[off.size() / 2]);  // covers most of the samples
      EXPECT_LE(n.spread, off.back() + 1e-6);
      saw_joint = true;
    } else {
      EXPECT_FALSE(n.across_joint);
      EXPECT_EQ(n.spread, 0.0);  // a rigid distance: the template's tolerance
    }
  }
  EXPECT_TRUE(saw_joint);
}

// The in-segment spread measure_subject_geometry returns tells a rigid pair
// from a label that sat on a drifting point (a ghost beside the marker): the
// calibrated body keeps the template's length for that pair only.
TEST(RobustJointSpread, AnInSegmentLabelOnADriftingPointStrays) {
  const SkeletonModel model = figure();
  BodyModel body(model);
  const Index frames = 80, points = model.marker_count();
  const Eigen::MatrixX3d rest = model.rest();
  std::vector<float> xyz(static_cast<size_t>(frames * points * 3));
  std::vector<std::int32_t> labels(static_cast<size_t>(frames * points));
  std::vector<float> conf(labels.size(), 1.0f);
  // Marker 13 (tr2) wanders up to 6 cm off its place and back, towards and
  // away from tr1: its label is on a point that does not move with the thigh.
  const Eigen::Vector3d away = (rest.row(13) - rest.row(12)).normalized().transpose();
  for (Index f = 0; f < frames; ++f)
    for (Index m = 0; m < points; ++m) {
      Eigen::Vector3d x = rest.row(m).transpose();
      if (m == 13) x += 0.06 * std::sin(0.2 * static_cast<double>(f)) * away;
      for (int k = 0; k < 3; ++k) xyz[static_cast<size_t>((f * points + m) * 3 + k)] = static_cast<float>(x[k]);
      labels[static_cast<size_t>(f * points + m)] = static_cast<std::int32_t>(m);
    }
  const auto own_spread =
      measure_subject_geometry(body, PointFrames{xyz.data(), frames, points}, labels.data(), conf.data(), 0.5f);
  ASSERT_EQ(own_spread.size(), body.fit_sets().size());
  size_t thigh = body.fit_sets().size();
  for (size_t i = 0; i < body.fit_sets().size(); ++i)
    if (body.fit_sets()[i].markers.front() == 12) thigh = i;
  ASSERT_LT(thigh, body.fit_sets().size());
  const Eigen::MatrixXd& spread = own_spread[thigh];
  ASSERT_EQ(spread.rows(), 4);  // the thigh's fit set: tr1..tr3 and the hip's pelvis marker
  EXPECT_LT(spread(0, 2), 1e-6);  // tr1-tr3: rigid
  EXPECT_GT(spread(0, 1), 0.03);  // tr1-tr2: the drifting label
  EXPECT_GT(spread(1, 2), 0.0);
  EXPECT_EQ(spread(0, 3), 0.0);  // across the joint: not an in-segment distance
}

}  // namespace
}  // namespace mocaplabel::robust

namespace mocaplabel::robust {
namespace {

// Frames the user corrected measure the segment alone: the left thigh
// (tl1..tl3, markers 9-11) labeled with tl1 and tl3 exchanged in 40 of 60
// frames, right and corrected in the other 20, is measured as it is, not as
// the majority of its labels says.
TEST(RobustSubjectGeometry, ASegmentTheUserCorrectedIsMeasuredOnTheCorrectedFrames) {
  const SkeletonModel model = figure();
  const Index frames = 60, points = model.marker_count();
  const Eigen::MatrixX3d rest = model.rest();
  std::vector<float> xyz(static_cast<size_t>(frames * points * 3));
  std::vector<std::int32_t> labels(static_cast<size_t>(frames * points));
  std::vector<std::int32_t> forced(labels.size(), ForcedLabels::kFree);
  std::vector<float> conf(labels.size(), 1.0f);
  for (Index f = 0; f < frames; ++f)
    for (Index m = 0; m < points; ++m) {
      for (int k = 0; k < 3; ++k) xyz[static_cast<size_t>((f * points + m) * 3 + k)] = static_cast<float>(rest(m, k));
      const bool exchanged = f < 40 && (m == 9 || m == 11);
      labels[static_cast<size_t>(f * points + m)] = static_cast<std::int32_t>(exchanged ? 20 - m : m);
      if (f >= 40 && m == 9) forced[static_cast<size_t>(f * points + m)] = 9;
    }
  const PointFrames take{xyz.data(), frames, points};
  const auto thigh_length = [](const BodyModel& body) {
    for (const auto& s : body.fit_sets())
      if (s.markers.front() == 9) return s.lengths(0, 1);  // tl1-tl2
    return -1.0;
  };
  const double truth = (rest.row(9) - rest.row(10)).norm(), exchanged = (rest.row(11) - rest.row(10)).norm();
  ASSERT_GT(std::abs(truth - exchanged), 0.01);
  BodyModel by_majority(model), by_corrections(model);
  measure_subject_geometry(by_majority, take, labels.data(), conf.data(), 0.5f);
  measure_subject_geometry(by_corrections, take, labels.data(), conf.data(), 0.5f, forced.data());
  EXPECT_NEAR(thigh_length(by_majority), exchanged, 1e-6);
  EXPECT_NEAR(thigh_length(by_corrections), truth, 1e-6);
}

}  // namespace
}  // namespace mocaplabel::robust
