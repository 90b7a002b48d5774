// Heading search and one-frame initialisation on a small articulated body
// placed at random headings, places and sizes.
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "mocaplabel/robust/body_model.hpp"
#include "mocaplabel/robust/initialisation.hpp"

namespace mocaplabel::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A stick figure, Z up, 1.8 m: pelvis, torso, head, two legs, two arms,
// markers placed asymmetrically so every heading is distinguishable.
SkeletonModel figure() {
  MarkerSet set("fig", {"pelvis", "torso", "head", "thigh_l", "thigh_r", "arm_l", "arm_r"}, {-1, 0, 1, 0, 0, 1, 1},
                {"p1", "p2", "p3", "t1", "t2", "t3", "h1", "h2", "h3", "tl1", "tl2", "tl3", "tr1", "tr2", "tr3", "al1",
                 "al2", "ar1", "ar2"},
                {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 5, 5, 6, 6});
  Positions rest(19, 3);
  rest << 0.12, 0.08, 1.0, -0.12, 0.08, 1.0, 0.0, -0.1, 1.05,  // pelvis
      0.0, 0.1, 1.35, 0.18, -0.02, 1.45, -0.18, -0.02, 1.45,     // torso
      0.07, 0.05, 1.7, -0.07, 0.05, 1.7, 0.0, -0.02, 1.8,        // head
      -0.1, 0.06, 0.8, -0.14, 0.0, 0.6, -0.1, -0.06, 0.45,       // thigh_l
      0.1, 0.06, 0.8, 0.14, 0.0, 0.62, 0.1, -0.05, 0.42,         // thigh_r
      -0.25, 0.0, 1.25, -0.28, 0.04, 1.0,                        // arm_l
      0.25, 0.0, 1.25, 0.28, 0.04, 1.0;                          // arm_r
  return SkeletonModel(set, rest);
}

TEST(RobustInitialisation, YawSearchFindsTheHeading) {
  const SkeletonModel model = figure();
  const BodyModel body(model);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::RowVector3d mean = model.rest().colwise().mean();
  const Eigen::MatrixX3d centred = model.rest().rowwise() - mean;
  for (double deg : {0.0, 37.0, 95.0, 181.0, 270.0, 333.0}) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(deg * kPi / 180.0, up).toRotationMatrix();
    Eigen::MatrixX3d points = (centred * r.transpose()).rowwise() + Eigen::RowVector3d(3.0, -2.0, 1.0);
    double cost = 1.0;
    const double yaw = search_yaw(centred, points, up, 0.1, &cost);
    double err = std::fmod(std::abs(yaw * 180.0 / kPi - deg), 360.0);
    err = std::min(err, 360.0 - err);
    EXPECT_LT(err, 2.0) << "heading " << deg;
    EXPECT_LT(cost, 0.01);
  }
}

TEST(RobustInitialisation, LabelsAnyHeadingPlaceAndSize) {
  const SkeletonModel model = figure();
  const BodyModel body(model);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (int trial = 0; trial < 20; ++trial) {
    const double yaw = 2.0 * kPi * u(rng), scale = 0.85 + 0.3 * u(rng);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, up).toRotationMatrix();
    const Eigen::RowVector3d at(10.0 * u(rng) - 5.0, 10.0 * u(rng) - 5.0, 0.0);
    // The points come in a shuffled order; row i of points is marker perm[i].
    std::vector<int> perm(19);
    for (int i = 0; i < 19; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    Eigen::MatrixX3d points(19, 3);
    for (int i = 0; i < 19; ++i) {
      const Eigen::Vector3d p = scale * (r * model.rest().row(perm[i]).transpose());
      points.row(i) = p.transpose() + at + Eigen::RowVector3d(noise(rng), noise(rng), noise(rng));
    }
    const InitResult res = initialise_frame(body, points, up, 0.05 * body.height());
    ASSERT_EQ(res.assigned, 19) << "trial " << trial;
    for (int i = 0; i < 19; ++i) EXPECT_EQ(res.point_of_marker[perm[i]], i) << "trial " << trial;
    EXPECT_NEAR(res.scale, scale, 0.05 * scale);
  }
}

TEST(RobustInitialisation, TooFewPointsAssignNothing) {
  const SkeletonModel model = figure();
  const BodyModel body(model);
  Eigen::MatrixX3d points(2, 3);
  points << 0, 0, 0, 1, 1, 1;
  const InitResult res = initialise_frame(body, points, Eigen::Vector3d::UnitZ(), 0.1);
  EXPECT_EQ(res.assigned, 0);
  EXPECT_EQ(res.cost, 1.0);
}

}  // namespace
}  // namespace mocaplabel::robust
