// Heading search and one-frame initialisation on a small articulated body
// placed at random headings, places and sizes.
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "robust/body_model.hpp"
#include "robust/initialisation.hpp"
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

// Lying on the back or the side, head down, in a cartwheel: whatever way up
// the body is, the start lays the template along it (up is only the first
// axis it tries).
TEST(RobustInitialisation, LabelsABodyInAnyOrientation) {
  const SkeletonModel model = figure();
  const BodyModel body(model);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<Eigen::Matrix3d> turns{
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(),  // on the back
      Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix(),  // on the front
      Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix(),  // head down
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix()};  // on the side
  for (int trial = 0; trial < 8; ++trial) {  // and at random
    Eigen::Quaterniond q(noise(rng), noise(rng), noise(rng), noise(rng));
    turns.push_back(q.normalized().toRotationMatrix());
  }
  for (size_t k = 0; k < turns.size(); ++k) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(2.0 * kPi * u(rng), up).toRotationMatrix() * turns[k];
    Eigen::MatrixX3d points(19, 3);
    for (int i = 0; i < 19; ++i)
      points.row(i) = (r * model.rest().row(i).transpose()).transpose() + Eigen::RowVector3d(1.0, -2.0, 0.4) +
                      Eigen::RowVector3d(noise(rng), noise(rng), noise(rng));
    const InitResult res = initialise_frame(body, points, up, 0.05 * body.height());
    for (int m = 0; m < 19; ++m) EXPECT_EQ(res.point_of_marker[static_cast<size_t>(m)], m) << "turn " << k;
    EXPECT_NEAR(res.scale, 1.0, 0.05) << "turn " << k;
  }
}

// A reflection metres off the body (a light, a shiny wall) must not size or
// place the template: it would take the extent and the centre with it.
TEST(RobustInitialisation, AFarReflectionNeitherSizesNorPlacesTheBody) {
  const SkeletonModel model = figure();
  const BodyModel body(model);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (const Eigen::RowVector3d& stray :
       {Eigen::RowVector3d(0.3, 0.2, 2.5 * body.height()), Eigen::RowVector3d(2.0 * body.height(), 0.5, 1.0)}) {
    Eigen::MatrixX3d points(20, 3);
    points.topRows(19) = model.rest();
    points.row(19) = stray;
    const InitResult res = initialise_frame(body, points, up, 0.05 * body.height());
    ASSERT_EQ(res.assigned, 19);
    for (int i = 0; i < 19; ++i) EXPECT_EQ(res.point_of_marker[i], i);
    EXPECT_NEAR(res.scale, 1.0, 0.05);
  }
}

TEST(RobustInitialisation, LabelsLimbsOfAnotherBuild) {
  // The subject's right thigh is 40 % longer and left arm 30 % shorter than
  // the template's (each scaled about its joint): a start that only scales
  // the whole body leaves their far markers beyond the gate or on a neighbour.
  const SkeletonModel model = figure();
  const BodyModel body(model);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::MatrixX3d subject = model.rest();
  const std::vector<std::pair<std::string, double>> limbs{{"thigh_r", 1.4}, {"arm_l", 0.7}};
  for (const auto& [name, factor] : limbs) {
    for (const auto& set : body.fit_sets()) {
      if (model.marker_set().segment_names()[static_cast<size_t>(set.segment)] != name) continue;
      ASSERT_GT(set.markers.size(), static_cast<size_t>(set.own)) << name << " has no joint marker";
      const Eigen::RowVector3d pivot = model.rest().row(set.markers.back());
      for (int i = 0; i < set.own; ++i) {
        const int m = set.markers[static_cast<size_t>(i)];
        subject.row(m) = pivot + factor * (model.rest().row(m) - pivot);
      }
    }
  }
  for (double deg : {0.0, 70.0, 200.0}) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(deg * kPi / 180.0, up).toRotationMatrix();
    const Eigen::MatrixX3d points = (subject * r.transpose()).rowwise() + Eigen::RowVector3d(1.0, 2.0, 0.0);
    const InitResult res = initialise_frame(body, points, up, 0.05 * body.height());
    for (int m = 0; m < 19; ++m)
      EXPECT_EQ(res.point_of_marker[static_cast<size_t>(m)], m)
          << model.marker_set().marker_names()[static_cast<size_t>(m)] << " at " << deg;
  }
}

// A thigh flexed about the hip (sitting, kneeling): the turn about the
// pelvis marker nearest the thigh (its link) keeps the thigh's distances to
// that marker, which flexing about a joint elsewhere changes by more than the
// gate; turned about the thigh's own marker nearest the link, where the
// pelvis puts it, the thigh is found.
TEST(RobustInitialisation, LabelsAThighFlexedAboutTheHip) {
  const SkeletonModel model = figure();
  const BodyModel body(model);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (double flex : {40.0, 60.0}) {
    Eigen::MatrixX3d subject = model.rest();
    const Eigen::Matrix3d lift = Eigen::AngleAxisd(-flex * kPi / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
    for (const auto& set : body.fit_sets()) {
      const std::string& name = model.marker_set().segment_names()[static_cast<size_t>(set.segment)];
      if (name != "thigh_l" && name != "thigh_r") continue;
      const Eigen::RowVector3d hip = model.rest().row(set.anchor);  // the thigh's marker nearest the pelvis
      for (int i = 0; i < set.own; ++i) {
        const int m = set.markers[static_cast<size_t>(i)];
        if (m != set.anchor) subject.row(m) = hip + (lift * (model.rest().row(m) - hip).transpose()).transpose();
      }
    }
    for (double deg : {0.0, 120.0}) {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(deg * kPi / 180.0, up).toRotationMatrix();
      const Eigen::MatrixX3d points = (subject * r.transpose()).rowwise() + Eigen::RowVector3d(-1.0, 0.5, 0.0);
      const InitResult res = initialise_frame(body, points, up, 0.05 * body.height());
      for (int m = 0; m < 19; ++m)
        EXPECT_EQ(res.point_of_marker[static_cast<size_t>(m)], m)
            << model.marker_set().marker_names()[static_cast<size_t>(m)] << " flexed " << flex << " at " << deg;
    }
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
