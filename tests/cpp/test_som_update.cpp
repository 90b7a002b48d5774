// The SOM's building blocks on hand-computed cases: the update rule (Eq. 1),
// the winner, segment-length preservation, the random stream, the parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/som/som_frame.hpp"
#include "test_som_models.hpp"

using namespace mocaplabel;

TEST(SomUpdateRule, HandComputedTwoNeurons) {
  Positions n(2, 3);
  n << 0.0, 0.0, 0.0, 0.03, 0.0, 0.0;
  SomParams p;
  p.epsilon = 0.1, p.sigma = 0.03, p.lpm = 0.5;
  const int b = present_point(n, Eigen::Vector3d(0.01, 0.0, 0.0), p);
  EXPECT_EQ(b, 0);
  // winner: 0 + 0.1 * 0.01
  EXPECT_NEAR(n(0, 0), 0.001, 1e-15);
  // the other: h = exp(-0.03^2 / (2 * 0.03^2)) from the winner's old position
  const double rate = 0.1 * 0.5 * std::exp(-0.5);
  EXPECT_NEAR(n(1, 0), 0.03 + rate * (0.01 - 0.03), 1e-15);
  EXPECT_DOUBLE_EQ(n(1, 1), 0.0);
  EXPECT_DOUBLE_EQ(n(1, 2), 0.0);
}

TEST(SomUpdateRule, MovesAlongThePointDirectionIn3D) {
  Positions n(3, 3);
  n << 0, 0, 0, 0, 0.02, 0, 1, 1, 1;
  SomParams p;  // the paper's defaults
  const Eigen::Vector3d x(0.01, -0.01, 0.02);
  const Positions before = n;
  present_point(n, x, p);
  EXPECT_TRUE(n.row(0).isApprox(before.row(0) + 0.049 * (x.transpose() - before.row(0)), 1e-14));
  const double h1 = std::exp(-0.02 * 0.02 / (2 * 0.03 * 0.03));
  EXPECT_TRUE(n.row(1).isApprox(before.row(1) + 0.049 * 0.4 * h1 * (x.transpose() - before.row(1)), 1e-14));
  // A neuron 1.7 m away is practically untouched.
  EXPECT_LT((n.row(2) - before.row(2)).norm(), 1e-300);
}

TEST(SomUpdateRule, LpmZeroMovesOnlyTheWinner) {
  Positions n(2, 3);
  n << 0, 0, 0, 0.01, 0, 0;
  SomParams p;
  p.lpm = 0.0;
  present_point(n, Eigen::Vector3d(-0.01, 0, 0), p);
  EXPECT_NEAR(n(0, 0), -0.049 * 0.01, 1e-16);
  EXPECT_DOUBLE_EQ(n(1, 0), 0.01);
}

TEST(SomUpdateRule, WinnerIsNearestLowestIndexOnTie) {
  Positions n(3, 3);
  n << 1, 0, 0, -1, 0, 0, 0, 3, 0;
  EXPECT_EQ(nearest_neuron(n, Eigen::Vector3d(0, 0, 0)), 0);
  EXPECT_EQ(nearest_neuron(n, Eigen::Vector3d(-0.1, 0, 0)), 1);
  EXPECT_EQ(nearest_neuron(n, Eigen::Vector3d(0, 2, 0)), 2);
}

TEST(SomSegmentLengths, HandComputedChain) {
  MarkerSet set("chain", {"a", "b", "c"}, {-1, 0, 1}, {"A", "B", "C"}, {0, 1, 2});
  Positions rest(3, 3);
  rest << 0, 0, 0, 1, 0, 0, 1, 1, 0;
  const SomTree tree{SkeletonModel(set, rest)};
  Positions n(3, 3);
  n << 0, 0, 0, 2, 0, 0, 2, 3, 0;
  preserve_segment_lengths(n, tree);
  EXPECT_TRUE(n.row(0).isApprox(Eigen::RowVector3d(0, 0, 0)));
  EXPECT_TRUE(n.row(1).isApprox(Eigen::RowVector3d(1, 0, 0)));
  // C keeps its direction from the already moved B: (1, 3, 0) / sqrt(10).
  EXPECT_TRUE(n.row(2).isApprox(Eigen::RowVector3d(1 + 1 / std::sqrt(10.0), 3 / std::sqrt(10.0), 0), 1e-14));
}

TEST(SomSegmentLengths, SymmetricStepMovesParentAndChildHalfWay) {
  MarkerSet set("pair", {"a", "b"}, {-1, 0}, {"A", "B"}, {0, 1});
  Positions rest(2, 3);
  rest << 0, 0, 0, 1, 0, 0;
  const SomTree tree{SkeletonModel(set, rest)};
  Positions n(2, 3);
  n << 0, 0, 0, 2, 0, 0;  // one metre too long
  preserve_segment_lengths(n, tree, true);
  EXPECT_TRUE(n.row(0).isApprox(Eigen::RowVector3d(0.5, 0, 0)));
  EXPECT_TRUE(n.row(1).isApprox(Eigen::RowVector3d(1.5, 0, 0)));
}

TEST(SomSegmentLengths, RestoresEveryRestLengthAfterRandomDisplacement) {
  const SkeletonModel model = som_test::figure();
  const SomTree tree(model);
  std::mt19937 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.05);
  for (int trial = 0; trial < 20; ++trial) {
    Positions n = som_test::transformed(model.rest(), som_test::random_rotation(rng), Eigen::Vector3d(1, 2, 3));
    for (Index i = 0; i < n.rows(); ++i)
      for (int k = 0; k < 3; ++k) n(i, k) += jitter(rng);
    preserve_segment_lengths(n, tree);
    for (int m = 0; m < model.marker_count(); ++m) {
      const int p = tree.parents[m];
      if (p >= 0) EXPECT_NEAR((n.row(m) - n.row(p)).norm(), model.rest_lengths()[m], 1e-12);
    }
  }
}

TEST(SomSegmentLengths, ParentsComeBeforeChildren) {
  const SomTree tree(som_test::figure());
  std::vector<int> rank(tree.parents.size());
  for (size_t i = 0; i < tree.root_to_leaves.size(); ++i) rank[tree.root_to_leaves[i]] = static_cast<int>(i);
  for (size_t m = 0; m < tree.parents.size(); ++m)
    if (tree.parents[m] >= 0) EXPECT_LT(rank[tree.parents[m]], rank[m]);
}

TEST(SomRandom, SplitMix64KnownOutputsAndShuffleIsAPermutation) {
  SplitMix64 s(0);
  EXPECT_EQ(s.next(), 0xE220A8397B1DCDAFull);  // splitmix64.c, seed 0
  EXPECT_EQ(s.next(), 0x6E789E6AA1B965F4ull);
  std::vector<int> items(50);
  std::iota(items.begin(), items.end(), 0);
  SplitMix64 a = frame_stream(9, 3), b = frame_stream(9, 3);
  std::vector<int> x = items, y = items;
  shuffle(x, a);
  shuffle(y, b);
  EXPECT_EQ(x, y);
  EXPECT_NE(x, items);
  std::sort(x.begin(), x.end());
  EXPECT_EQ(x, items);
  SplitMix64 c = frame_stream(9, 4);
  std::vector<int> z = items;
  shuffle(z, c);
  EXPECT_NE(z, y);
}

TEST(SomParams, ValidateRejectsBadValues) {
  EXPECT_NO_THROW(SomParams{}.validate());
  auto with = [](auto change) {
    SomParams p;
    change(p);
    return p;
  };
  EXPECT_THROW(with([](SomParams& p) { p.epsilon = std::nan(""); }).validate(), InvalidArgument);
  EXPECT_THROW(with([](SomParams& p) { p.epsilon = 0; }).validate(), InvalidArgument);
  EXPECT_THROW(with([](SomParams& p) { p.epsilon = 1.5; }).validate(), InvalidArgument);
  EXPECT_THROW(with([](SomParams& p) { p.sigma = -0.01; }).validate(), InvalidArgument);
  EXPECT_THROW(with([](SomParams& p) { p.lpm = 2; }).validate(), InvalidArgument);
  EXPECT_THROW(with([](SomParams& p) { p.max_iterations = 0; }).validate(), InvalidArgument);
  EXPECT_THROW(with([](SomParams& p) { p.tolerance = -1; }).validate(), InvalidArgument);
}
