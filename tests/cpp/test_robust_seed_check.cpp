// The second sweep's seed is checked against a fresh one-frame start
// (drop_doubtful_seed_labels): labels the start disagrees with leave the seed
// only where the start fits the body better than the seed's labels.
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "robust/body_model.hpp"
#include "robust/seed_check.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

struct OneFrame {
  SkeletonModel model = robust_test::figure();
  BodyModel body{model};
  std::vector<float> xyz;
  PointFrames take;
  std::vector<std::int32_t> labels;
  std::vector<float> conf;

  explicit OneFrame(unsigned seed) {
    std::mt19937 rng(seed);
    const Eigen::MatrixX3d x = robust_test::random_rigid_pose(model.rest(), rng, 0.002, 1.0);
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(x(r, c)));
    take = PointFrames{xyz.data(), 1, model.marker_count()};
    for (int m = 0; m < model.marker_count(); ++m) labels.push_back(m), conf.push_back(0.9f);
  }
  OneFrame(const OneFrame&) = delete;  // take points into xyz
  OneFrame& operator=(const OneFrame&) = delete;
  int run() {
    return drop_doubtful_seed_labels(body, take, 0, Eigen::Vector3d::UnitZ(), 0.05 * body.height(), labels.data(),
                                     conf.data());
  }
};

TEST(RobustSeedCheck, RightLabelsStayInTheSeed) {
  OneFrame x(3);
  const std::vector<std::int32_t> before = x.labels;
  EXPECT_EQ(x.run(), 0);
  EXPECT_EQ(x.labels, before);
}

// A head marker's and a thigh marker's labels exchanged (h1 and tl1): the
// fresh start fits better, so those two leave the seed and the rest stay.
TEST(RobustSeedCheck, LabelsTheFreshStartDisagreesWithLeaveTheSeed) {
  OneFrame x(4);
  constexpr int kHead = 6, kThigh = 9;
  std::swap(x.labels[kHead], x.labels[kThigh]);
  EXPECT_EQ(x.run(), 2);
  for (int s = 0; s < x.model.marker_count(); ++s) {
    const bool moved = s == kHead || s == kThigh;
    EXPECT_EQ(x.labels[static_cast<size_t>(s)], moved ? -1 : s) << s;
    EXPECT_EQ(x.conf[static_cast<size_t>(s)], moved ? 0.0f : 0.9f) << s;
  }
}

}  // namespace
}  // namespace mocaplabel::robust
