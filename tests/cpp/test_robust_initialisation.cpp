// Heading search and one-frame initialisation on a small articulated body
// placed at random headings, places and sizes.
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "mocaplabel/robust/body_model.hpp"
#include "mocaplabel/robust/initialisation.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;

using robust_test::figure;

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
