// The SOM over a take: clean copies are labeled completely, empty frames keep
// the neurons, the error metric and the grid search, and bad input throws.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/som/error_metric.hpp"
#include "mocaplabel/som/grid_search.hpp"
#include "mocaplabel/som/som_labeler.hpp"
#include "test_som_models.hpp"

using namespace mocaplabel;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// A take of the figure turning slowly about the vertical while walking
// forward, slots shuffled per frame, `extra` empty slots; truth holds the
// marker of every slot (-1 for none).
struct Take {
  std::vector<float> xyz;
  std::vector<int> truth;
  Index frames, slots;
  PointFrames view() const { return PointFrames{xyz.data(), frames, slots}; }
};

Take moving_copy(const SkeletonModel& model, Index frames, Index extra, unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Matrix3d start = som_test::random_rotation(rng);
  const Index m = model.marker_count();
  Take t{{}, {}, frames, m + extra};
  t.xyz.assign(static_cast<size_t>(frames * t.slots * 3), kNaN);
  t.truth.assign(static_cast<size_t>(frames * t.slots), -1);
  std::vector<int> slot(static_cast<size_t>(t.slots));
  for (Index f = 0; f < frames; ++f) {
    const double time = static_cast<double>(f);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.02 * time, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Positions p = som_test::transformed(model.rest(), start * turn, Eigen::Vector3d(0.01 * time, 0, 0));
    std::iota(slot.begin(), slot.end(), 0);
    std::shuffle(slot.begin(), slot.end(), rng);
    for (Index i = 0; i < m; ++i) {
      const Index s = slot[i];
      for (int k = 0; k < 3; ++k) t.xyz[(f * t.slots + s) * 3 + k] = static_cast<float>(p(i, k));
      t.truth[f * t.slots + s] = static_cast<int>(i);
    }
  }
  return t;
}

}  // namespace

TEST(SomLabeler, CleanMovingCopyIsLabeledCompletely) {
  const SkeletonModel model = som_test::figure();
  for (unsigned seed : {1u, 2u, 3u}) {
    const Take take = moving_copy(model, 30, 3, seed);
    const Labeling l = som_label(model, take.view(), SomParams{}, seed);
    ASSERT_EQ(l.labels.size(), take.truth.size());
    for (size_t i = 0; i < take.truth.size(); ++i)
      ASSERT_EQ(l.labels[i], take.truth[i]) << "seed " << seed << " at " << i;
    for (size_t i = 0; i < take.truth.size(); ++i)
      if (take.truth[i] >= 0) EXPECT_GT(l.confidence[i], 0.9f);
    for (int n : l.iterations) EXPECT_GE(n, 1);
  }
}

TEST(SomLabeler, EmptyFrameKeepsNeuronsWithZeroIterations) {
  const SkeletonModel model = som_test::figure();
  Take take = moving_copy(model, 5, 0, 4);
  std::fill(take.xyz.begin() + 2 * take.slots * 3, take.xyz.begin() + 3 * take.slots * 3, kNaN);
  const Labeling l = som_label(model, take.view(), SomParams{}, 0);
  EXPECT_EQ(l.iterations[2], 0);
  const Index stride = l.markers * 3;
  const auto frame = [&](Index f) { return l.positions.begin() + f * stride; };
  EXPECT_TRUE(std::equal(frame(1), frame(2), frame(2)));
  for (Index s = 0; s < take.slots; ++s) EXPECT_EQ(l.labels[2 * take.slots + s], -1);
}

TEST(SomLabeler, SameSeedSameResult) {
  const SkeletonModel model = som_test::figure();
  const Take take = moving_copy(model, 6, 2, 5);
  const Labeling a = som_label(model, take.view(), SomParams{}, 42);
  const Labeling b = som_label(model, take.view(), SomParams{}, 42);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.labels, b.labels);
}

TEST(SomLabeler, BadInputThrows) {
  const SkeletonModel model = som_test::figure();
  Take take = moving_copy(model, 3, 1, 6);
  SomParams bad;
  bad.sigma = 0.0;
  EXPECT_THROW(som_label(model, take.view(), bad), InvalidArgument);
  EXPECT_THROW(som_label(model, PointFrames{take.xyz.data(), 0, take.slots}, SomParams{}), InvalidArgument);
  std::fill(take.xyz.begin(), take.xyz.begin() + take.slots * 3, kNaN);
  EXPECT_THROW(som_label(model, take.view(), SomParams{}), InvalidArgument);
}

TEST(SomLabeler, ProgressCanCancel) {
  const SkeletonModel model = som_test::figure();
  const Take take = moving_copy(model, 4, 0, 7);
  int calls = 0;
  ProgressFn stop_at_two = [&](std::int64_t done, std::int64_t) {
    ++calls;
    return done < 2;
  };
  EXPECT_THROW(som_label(model, take.view(), SomParams{}, 0, stop_at_two), Cancelled);
  EXPECT_EQ(calls, 3);  // 0, 1, 2
}

TEST(SomError, HandComputedFrame) {
  // One frame, two points, neurons placed by hand.
  Labeling l(1, 3, 2);
  l.labels = {1, -1, 0};
  l.iterations = {10};
  l.positions = {0, 0, 0, 1, 0, 0};
  const std::vector<float> xyz = {1, 0.3f, 0, 9, 9, 9, 0, 0, 0.1f};
  const PointFrames pts{xyz.data(), 1, 3};
  const SomError e = som_error(l, pts, 50);
  const double mean_d = (0.3 + 0.1) / 2;  // |x - s| of the two labeled points (float precision)
  EXPECT_NEAR(e.per_frame[0], std::sqrt(0.2 * 0.2 + mean_d), 1e-7);
  EXPECT_NEAR(e.mean, e.per_frame[0], 1e-15);
  Labeling no_positions = l;
  no_positions.positions.clear();
  EXPECT_THROW(som_error(no_positions, pts, 50), InvalidArgument);
  EXPECT_THROW(som_error(l, pts, 0), InvalidArgument);
}

TEST(SomGridSearch, BestIsTheSmallestErrorAndCellsAreRuns) {
  const SkeletonModel model = som_test::figure();
  const Take take = moving_copy(model, 4, 1, 8);
  SomParams base;
  base.max_iterations = 20;
  const std::vector<double> eps{0.02, 0.1}, sig{0.02, 0.04}, lpm{0.0, 0.4, 1.0};
  const SomGrid g = som_grid_search(model, take.view(), eps, sig, lpm, base, 3);
  ASSERT_EQ(g.errors.size(), 12u);
  const auto best = std::min_element(g.errors.begin(), g.errors.end()) - g.errors.begin();
  EXPECT_EQ(g.best_epsilon, eps[best / 6]);
  EXPECT_EQ(g.best_sigma, sig[(best / 3) % 2]);
  EXPECT_EQ(g.best_lpm, lpm[best % 3]);
  SomParams cell = base;
  cell.epsilon = 0.1, cell.sigma = 0.02, cell.lpm = 1.0;  // index (1, 0, 2) = 1*6 + 0*3 + 2
  EXPECT_DOUBLE_EQ(g.errors[8], som_error(som_label(model, take.view(), cell, 3), take.view(), 20).mean);
  EXPECT_THROW(som_grid_search(model, take.view(), {}, sig, lpm, base), InvalidArgument);
  EXPECT_THROW(som_grid_search(model, take.view(), eps, {0.03, std::nan("")}, lpm, base), InvalidArgument);
}
