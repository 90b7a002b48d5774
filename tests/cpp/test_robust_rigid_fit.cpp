// Kabsch / Umeyama recovers a known pose from noiseless and noisy points.
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "robust/rigid_fit.hpp"

namespace mocaplabel::robust {
namespace {

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// n points drawn uniformly from the cube [-1, 1]^3.
Eigen::MatrixX3d random_points(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixX3d points(n, 3);
  for (int i = 0; i < n; ++i) points.row(i) << u(rng), u(rng), u(rng);
  return points;
}

TEST(RobustRigidFit, RecoversRandomRotationAndTranslation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::MatrixX3d src = random_points(rng, 6);
    const Eigen::Matrix3d r = random_rotation(rng);
    const Eigen::Vector3d t(u(rng) * 5, u(rng) * 5, u(rng) * 5);
    Eigen::MatrixX3d dst = (src * r.transpose()).rowwise() + t.transpose();
    const RigidTransform fit = fit_rigid(src, dst, {});
    EXPECT_LT((fit.rotation - r).norm(), 1e-9);
    EXPECT_LT((fit.translation - t).norm(), 1e-9);
    EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
  }
}

TEST(RobustRigidFit, RecoversScaleWhenAsked) {
  std::mt19937 rng(8);
  const Eigen::MatrixX3d src = random_points(rng, 5);
  const Eigen::Matrix3d r = random_rotation(rng);
  Eigen::MatrixX3d dst = (1.3 * src * r.transpose()).rowwise() + Eigen::RowVector3d(0.1, 0.2, 0.3);
  const RigidTransform fit = fit_rigid(src, dst, {}, true);
  EXPECT_NEAR(fit.scale, 1.3, 1e-9);
  EXPECT_LT((fit.rotation - r).norm(), 1e-9);
  EXPECT_NEAR(fit_rigid(src, dst, {}).scale, 1.0, 0.0);  // rigid unless asked
}

TEST(RobustRigidFit, MirroredPointsStillGiveAProperRotation) {
  Eigen::MatrixX3d src(4, 3), dst(4, 3);
  src << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  dst = src;
  dst.col(2) *= -1.0;  // a reflection: no rotation reaches it
  const RigidTransform fit = fit_rigid(src, dst, {});
  EXPECT_NEAR(fit.rotation.determinant(), 1.0, 1e-12);
}

TEST(RobustRigidFit, WeightsPickTheTrustedPoints) {
  Eigen::MatrixX3d src(4, 3), dst(4, 3);
  src << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  dst = src;
  dst.row(3) << 5, 5, 5;  // an outlier with no weight
  const RigidTransform fit = fit_rigid(src, dst, {1.0, 1.0, 1.0, 0.0});
  EXPECT_LT((fit.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  EXPECT_LT(fit.translation.norm(), 1e-9);
}

// The exchange checks compare these residuals: none for the shape moved and
// scaled, a clear one once two of its points are exchanged.
TEST(RobustRigidFit, SimilarityResidualIgnoresPoseAndSizeNotAnExchange) {
  std::mt19937 rng(9);
  const Eigen::MatrixX3d shape = random_points(rng, 4);
  const Eigen::Matrix3d r = random_rotation(rng);
  Eigen::MatrixX3d seen = (0.7 * shape * r.transpose()).rowwise() + Eigen::RowVector3d(2.0, -1.0, 0.5);
  EXPECT_LT(similarity_residual(shape, seen), 1e-18);
  seen.row(0).swap(seen.row(1));
  EXPECT_GT(similarity_residual(shape, seen), 1e-3);
}

}  // namespace
}  // namespace mocaplabel::robust
