// The mirror (chirality) check on a small figure whose pelvis is symmetric:
// two labels exchanged leave every distance as it was, only the signs of the
// tetrahedra with the markers around the pelvis tell. The take is another
// subject (10 % larger, each marker a centimetre off the template), seen in
// random poses of the whole body.
#include <cmath>
#include <cstdint>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "robust/body_model.hpp"
#include "robust/chirality_check.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

using robust_test::figure;

// frames x markers points, slot = marker: the other subject turned and moved
// at random, with 2 mm of noise per coordinate.
std::vector<float> another_subject_take(const SkeletonModel& model, int frames, std::mt19937& rng) {
  std::normal_distribution<double> build(0.0, 0.01), noise(0.0, 0.002);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), tilt(-0.3, 0.3), place(-2.0, 2.0);
  Eigen::MatrixX3d subject = model.rest() * 1.1;
  for (Eigen::Index r = 0; r < subject.rows(); ++r)
    for (int c = 0; c < 3; ++c) subject(r, c) += build(rng);
  std::vector<float> xyz;
  for (int f = 0; f < frames; ++f) {
    const Eigen::Matrix3d rot = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(tilt(rng), Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
    const Eigen::Vector3d shift(place(rng), place(rng), 0.0);
    for (Eigen::Index r = 0; r < subject.rows(); ++r) {
      const Eigen::Vector3d x = rot * subject.row(r).transpose() + shift;
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(x[c] + noise(rng)));
    }
  }
  return xyz;
}

std::vector<std::int32_t> identity_labels(int frames, int markers) {
  std::vector<std::int32_t> labels;
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < markers; ++m) labels.push_back(m);
  return labels;
}

void exchange(std::vector<std::int32_t>& labels, int a, int b) {
  for (auto& l : labels) l = l == a ? b : (l == b ? a : l);
}

// The figure as the template and a 40-frame take of the other subject, with
// the labels that are right (slot = marker).
struct AnotherSubject {
  static constexpr int frames = 40;
  SkeletonModel model = figure();
  BodyModel body{model};
  int markers = model.marker_count();
  std::vector<float> xyz;
  PointFrames take;

  explicit AnotherSubject(unsigned seed) {
    std::mt19937 rng(seed);
    xyz = another_subject_take(model, frames, rng);
    take = PointFrames{xyz.data(), frames, markers};
  }
  AnotherSubject(const AnotherSubject&) = delete;  // take points into xyz
  AnotherSubject& operator=(const AnotherSubject&) = delete;
  std::vector<std::int32_t> right_labels() const { return identity_labels(frames, markers); }
};

TEST(RobustChirality, RightLabelsAreKept) {
  const AnotherSubject x(5);
  std::vector<std::int32_t> labels = x.right_labels();
  EXPECT_EQ(exchange_by_chirality(x.body, x.take, labels.data()), 0);
  EXPECT_EQ(labels, x.right_labels());
}

TEST(RobustChirality, MirroredSymmetricPelvisIsUndoneWhereDistancesCannot) {
  const AnotherSubject x(6);
  std::vector<std::int32_t> labels = x.right_labels();
  exchange(labels, 0, 1);  // p1 <-> p2
  EXPECT_EQ(exchange_by_chirality(x.body, x.take, labels.data()), 1);
  EXPECT_EQ(labels, x.right_labels());
}

TEST(RobustChirality, TwoMarkerLimbAndThreeMarkerSegmentsAreUndone) {
  const AnotherSubject x(7);
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{{15, 16}, {6, 7}, {9, 10}, {4, 5}}) {
    std::vector<std::int32_t> labels = x.right_labels();
    exchange(labels, a, b);
    EXPECT_EQ(exchange_by_chirality(x.body, x.take, labels.data()), 1) << a << "<->" << b;
    EXPECT_EQ(labels, x.right_labels()) << a << "<->" << b;
  }
}

TEST(RobustChirality, FramesWithAMirroredPairAreRepairedOthersKept) {
  const AnotherSubject x(8);
  std::vector<std::int32_t> labels = x.right_labels();
  EXPECT_EQ(exchange_mirrored_frames(x.body, x.take, labels.data()), 0);
  // The symmetric pelvis mirrored in frames 10..19 and the two-marker arm in 25..29.
  for (int f = 10; f < 20; ++f)
    std::swap(labels[static_cast<size_t>(f * x.markers)], labels[static_cast<size_t>(f * x.markers + 1)]);
  for (int f = 25; f < 30; ++f)
    std::swap(labels[static_cast<size_t>(f * x.markers + 15)], labels[static_cast<size_t>(f * x.markers + 16)]);
  EXPECT_EQ(exchange_mirrored_frames(x.body, x.take, labels.data()), 15);
  EXPECT_EQ(labels, x.right_labels());
}

}  // namespace
}  // namespace mocaplabel::robust
