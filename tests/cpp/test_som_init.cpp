// PCA initialisation: property tests over seeded random rigid motions, row
// permutations, uniform scaling and mirror images of the model.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include <Eigen/Dense>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/som/pca_init.hpp"
#include "test_som_models.hpp"

using namespace mocaplabel;

namespace {

Positions permuted(const Positions& p, std::vector<int>& order, std::mt19937& rng) {
  order.resize(static_cast<size_t>(p.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  Positions out(p.rows(), 3);
  for (Index i = 0; i < p.rows(); ++i) out.row(i) = p.row(order[i]);
  return out;
}

// The linear part of the least-squares affine map from a to b (rows matched).
Eigen::Matrix3d affine_part(const Positions& a, const Positions& b) {
  const Positions ac = a.rowwise() - a.colwise().mean();
  const Positions bc = b.rowwise() - b.colwise().mean();
  return (ac.transpose() * ac).ldlt().solve(ac.transpose() * bc).transpose();
}

}  // namespace

TEST(SomInit, RecoversRotatedTranslatedPermutedCopies) {
  const SkeletonModel model = som_test::figure();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> shift(-3.0, 3.0);
  std::vector<int> order;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d R = som_test::random_rotation(rng);
    const Eigen::Vector3d t(shift(rng), shift(rng), shift(rng));
    const Positions truth = som_test::transformed(model.rest(), R, t);
    const Positions got = som_initialise(model, permuted(truth, order, rng));
    EXPECT_LT((got - truth).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
  }
}

TEST(SomInit, RecoversHalfTurnsAboutEachAxis) {
  // A half turn about a principal axis flips the sign of the other two: exactly
  // the ambiguity the sign search must resolve.
  const SkeletonModel model = som_test::figure();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
    const Positions truth = som_test::transformed(model.rest(), R, Eigen::Vector3d(0.5, -1, 0));
    EXPECT_LT((som_initialise(model, truth) - truth).cwiseAbs().maxCoeff(), 1e-6) << "axis " << axis;
  }
}

TEST(SomInit, ScalesToTheCloud) {
  const SkeletonModel model = som_test::figure();
  std::mt19937 rng(5);
  const Eigen::Matrix3d R = som_test::random_rotation(rng);
  for (double s : {0.8, 1.25}) {
    const Positions truth = som_test::transformed(model.rest() * s, R, Eigen::Vector3d(0, 0, 1));
    EXPECT_LT((som_initialise(model, truth) - truth).cwiseAbs().maxCoeff(), 1e-6) << "scale " << s;
  }
}

TEST(SomInit, NeverMirrorsTheModel) {
  // A mirrored cloud cannot be matched by a proper rotation; the result must
  // still be the model turned (positive determinant), not the model mirrored.
  const SkeletonModel model = som_test::figure();
  std::mt19937 rng(11);
  std::vector<int> order;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = som_test::random_rotation(rng);
    const Eigen::Matrix3d mirror = R * Eigen::Vector3d(-1, 1, 1).asDiagonal();
    const Positions cloud = permuted(som_test::transformed(model.rest(), mirror, Eigen::Vector3d(1, 0, 0)), order, rng);
    const Positions got = som_initialise(model, cloud);
    EXPECT_GT(affine_part(model.rest(), got).determinant(), 0.0) << "trial " << trial;
    // ... and it still fits the cloud roughly: a mirrored figure is mostly itself.
    EXPECT_LT(mean_nearest_distance(cloud, got), 0.2);
  }
}

TEST(SomInit, RecoversACopyWithAStrayPoint) {
  const SkeletonModel model = som_test::figure();
  std::mt19937 rng(3);
  const Eigen::Matrix3d R = som_test::random_rotation(rng);
  const Positions truth = som_test::transformed(model.rest(), R, Eigen::Vector3d(0, 0, 0));
  Positions cloud(truth.rows() + 1, 3);
  cloud << truth, Eigen::RowVector3d(0.05, 0.05, 0.05);  // a ghost near the middle
  const Positions got = som_initialise(model, cloud);
  // The ghost shifts the median and the axes a little, not the labeling.
  for (Index m = 0; m < truth.rows(); ++m) {
    Index nearest = 0;
    (got.rowwise() - truth.row(m)).rowwise().squaredNorm().minCoeff(&nearest);
    EXPECT_EQ(nearest, m);
  }
}

TEST(SomInit, DegenerateCloudsGiveFiniteNeurons) {
  const SkeletonModel model = som_test::figure();
  Positions one(1, 3);
  one << 1, 2, 3;
  Positions got = som_initialise(model, one);
  EXPECT_TRUE(got.allFinite());
  EXPECT_LT((got.colwise().mean() - one.row(0)).norm(), 0.5);  // around the only point, at model scale
  Positions line(3, 3);
  line << 0, 0, 0, 0, 0, 1, 0, 0, 2;
  EXPECT_TRUE(som_initialise(model, line).allFinite());
}

TEST(SomInit, RejectsEmptyOrNonFiniteClouds) {
  const SkeletonModel model = som_test::figure();
  EXPECT_THROW(som_initialise(model, Positions(0, 3)), InvalidArgument);
  Positions bad(2, 3);
  bad << 0, 0, 0, std::nan(""), 0, 0;
  EXPECT_THROW(som_initialise(model, bad), InvalidArgument);
}

TEST(SomInit, SurvivesAMissingMarkerThatReordersTheExtents) {
  // The figure's height (1.69 m) just beats its span (1.68 m); without the head
  // markers the span is the longest axis, so the extent order pairs the axes
  // wrongly and only trying the other pairings finds the figure.
  const SkeletonModel model = som_test::figure();
  std::mt19937 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = som_test::random_rotation(rng);
    const Positions truth = som_test::transformed(model.rest(), R, Eigen::Vector3d(0, 1, 0));
    std::vector<Index> kept;
    for (Index m = 0; m < truth.rows(); ++m)
      if (model.marker_set().marker_names()[m] != "HEAD" && model.marker_set().marker_names()[m] != "LFHD")
        kept.push_back(m);
    Positions cloud(static_cast<Index>(kept.size()), 3);
    for (size_t i = 0; i < kept.size(); ++i) cloud.row(static_cast<Index>(i)) = truth.row(kept[i]);
    const Positions got = som_initialise(model, cloud);
    // The missing head shrinks the height scale (so the neck lands low), but
    // the figure stands the right way: a wrong pairing puts markers a metre off.
    int nearest_right = 0;
    for (Index m : kept) {
      EXPECT_LT((got.row(m) - truth.row(m)).norm(), 0.3) << "trial " << trial << " marker " << m;
      Index nearest = 0;
      (got.rowwise() - truth.row(m)).rowwise().squaredNorm().minCoeff(&nearest);
      nearest_right += nearest == m ? 1 : 0;
    }
    EXPECT_GE(nearest_right, static_cast<int>(kept.size()) - 1) << "trial " << trial;
  }
}
