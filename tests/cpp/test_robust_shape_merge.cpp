// Where the two sweeps disagree the shape decides (prefer_sweep_by_shape), and
// between two hidden markers the structure search weighs their tracks'
// headings (StructureQuery choice_scale).
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "robust/body_model.hpp"
#include "robust/shape_merge.hpp"
#include "robust/structure_search.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel::robust {
namespace {

using robust_test::figure;

constexpr int kFrames = 30;

// The figure itself turned and moved at random each frame, 1 mm noise; slot = marker.
std::vector<float> figure_take(const SkeletonModel& model, std::mt19937& rng) {
  std::vector<float> xyz;
  for (int f = 0; f < kFrames; ++f) {
    const Eigen::MatrixX3d x = robust_test::random_rigid_pose(model.rest(), rng, 0.001, 2.0);
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(x(r, c)));
  }
  return xyz;
}

struct TwoSweeps {
  SkeletonModel model = figure();
  BodyModel body{model};
  int markers = model.marker_count();
  std::vector<float> xyz;
  PointFrames take;
  std::vector<std::int32_t> a, b;
  std::vector<float> conf_a, conf_b;

  TwoSweeps() {
    std::mt19937 rng(3);
    xyz = figure_take(model, rng);
    take = PointFrames{xyz.data(), kFrames, markers};
    for (int f = 0; f < kFrames; ++f)
      for (int m = 0; m < markers; ++m) a.push_back(m);
    b = a;
    conf_a.assign(a.size(), 0.9f);
    conf_b.assign(a.size(), 0.9f);
  }
  TwoSweeps(const TwoSweeps&) = delete;  // take points into xyz
  TwoSweeps& operator=(const TwoSweeps&) = delete;
  size_t cell(int f, int slot) const { return static_cast<size_t>(f * markers + slot); }
  // Exchanges the labels of slots i and j in frames [from, to) of `labels`.
  void exchange(std::vector<std::int32_t>& labels, int i, int j, int from, int to) {
    for (int f = from; f < to; ++f) std::swap(labels[cell(f, i)], labels[cell(f, j)]);
  }
  long run() { return prefer_sweep_by_shape(body, take, a.data(), conf_a.data(), b.data(), conf_b.data(), 0.002); }
};

TEST(RobustShapeMerge, TheSweepWhoseLabelsFitTheShapeWins) {
  TwoSweeps x;
  x.exchange(x.b, 9, 10, 10, 20);  // tl1/tl2 exchanged by the second sweep in frames 10..19
  x.exchange(x.a, 6, 8, 22, 25);  // h1/h3 exchanged by the first sweep in frames 22..24
  EXPECT_EQ(x.run(), 13);
  for (int f = 0; f < kFrames; ++f)
    for (int s = 0; s < x.markers; ++s) {
      const bool b_wrong = f >= 10 && f < 20 && (s == 9 || s == 10);
      const bool a_wrong = f >= 22 && f < 25 && (s == 6 || s == 8);
      EXPECT_EQ(x.conf_b[x.cell(f, s)], b_wrong ? 0.0f : 0.9f) << f << " " << s;
      EXPECT_EQ(x.conf_a[x.cell(f, s)], a_wrong ? 0.0f : 0.9f) << f << " " << s;
    }
}

TEST(RobustShapeMerge, NoDecisionWithoutTheSameMarkersOrAClearFit) {
  TwoSweeps x;
  for (int f = 0; f < kFrames; ++f) x.b[x.cell(f, 12)] = -1;  // tr1 unlabeled by the second sweep
  x.exchange(x.b, 13, 14, 0, kFrames);  // and tr2/tr3 exchanged: not comparable
  EXPECT_EQ(x.run(), 0);
  for (float c : x.conf_a) EXPECT_EQ(c, 0.9f);
  for (float c : x.conf_b) EXPECT_EQ(c, 0.9f);
}

// One returning point wanted by two hidden markers whose distances fit it
// about alike: without the tracks' headings the better distance wins, with
// them the marker whose track heads there.
TEST(RobustStructureSearch, TrackHeadingDecidesBetweenTwoHiddenMarkers) {
  Eigen::MatrixX3d points(1, 3);
  points << 0.0, 0.1, 0.0;
  StructureQuery q;
  q.known.resize(2);
  q.known[0] = {{Eigen::Vector3d::Zero(), 0.10, 0.05}, {Eigen::Vector3d(0.1, 0.0, 0.0), 0.0, 1.0}};
  q.known[1] = {{Eigen::Vector3d::Zero(), 0.12, 0.05}, {Eigen::Vector3d(0.0, 0.1, 0.0), 0.0, 1.0}};
  q.pair_length = Eigen::MatrixXd::Zero(2, 2);
  q.pair_tolerance = q.pair_length;
  q.need = {1, 1};
  q.free_points = {0};
  EXPECT_EQ(search_structure(q, points).point, (std::vector<int>{0, -1}));
  q.known[0][1].choice_scale = q.known[1][1].choice_scale = 0.02;
  const StructureMatch m = search_structure(q, points);
  EXPECT_EQ(m.point, (std::vector<int>{-1, 0}));
  EXPECT_GT(m.quality[1], 0.5);  // the quality keeps the tolerances
}

}  // namespace
}  // namespace mocaplabel::robust
