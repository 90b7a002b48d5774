// What may support a find of the structure search: distances to markers,
// and expected places (a track's heading, a rigid fit's prediction) only
// beside at least one distance (StructureQuery::Constraint::supports).
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "mocaplabel/robust/structure_search.hpp"

namespace mocaplabel::robust {
namespace {

StructureQuery one_free_point(size_t missing) {
  StructureQuery q;
  q.known.resize(missing);
  q.pair_length = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(missing), static_cast<Eigen::Index>(missing));
  q.pair_tolerance = q.pair_length;
  q.need.assign(missing, 1);
  q.free_points = {0};
  return q;
}

// A wrist hidden ten frames whose elbow is hidden too: its heading's gate
// spans half a limb, and the free point there (the thigh's) must not be
// taken on the heading alone.
TEST(RobustStructureSupport, HeadingAloneFindsNothing) {
  Eigen::MatrixX3d points(1, 3);
  points << 0.2, 0.0, 0.0;
  StructureQuery q = one_free_point(1);
  q.known[0] = {{Eigen::Vector3d::Zero(), 0.0, 0.6, 0.0, false}};
  EXPECT_EQ(search_structure(q, points).point, (std::vector<int>{-1}));
  // The same place as a distance to a labeled marker does support it.
  q.known[0][0].supports = true;
  EXPECT_EQ(search_structure(q, points).point, (std::vector<int>{0}));
}

// A shank marker back while its mate is still hidden: one distance to the
// visible mate and its heading together meet a need of two.
TEST(RobustStructureSupport, HeadingCompletesOneDistance) {
  Eigen::MatrixX3d points(1, 3);
  points << 0.1, 0.0, 0.0;
  StructureQuery q = one_free_point(1);
  q.need = {2};
  q.known[0] = {{Eigen::Vector3d::Zero(), 0.1, 0.02}, {Eigen::Vector3d(0.1, 0.01, 0.0), 0.0, 0.1, 0.0, false}};
  const StructureMatch m = search_structure(q, points);
  EXPECT_EQ(m.point, (std::vector<int>{0}));
  EXPECT_GT(m.quality[0], 0.5);
  // Two places and no distance do not.
  q.known[0][0].supports = false;
  EXPECT_EQ(search_structure(q, points).point, (std::vector<int>{-1}));
}

// Two hidden markers found together: the distance between them counts.
TEST(RobustStructureSupport, DistanceBetweenTwoFindsCounts) {
  Eigen::MatrixX3d points(2, 3);
  points << 0.0, 0.0, 0.0, 0.25, 0.0, 0.0;
  StructureQuery q = one_free_point(2);
  q.free_points = {0, 1};
  q.known[0] = {{Eigen::Vector3d(0.0, 0.01, 0.0), 0.0, 0.2, 0.0, false}};
  q.known[1] = {{Eigen::Vector3d(0.25, 0.01, 0.0), 0.0, 0.2, 0.0, false}};
  q.pair_length(0, 1) = q.pair_length(1, 0) = 0.25;
  q.pair_tolerance(0, 1) = q.pair_tolerance(1, 0) = 0.02;
  EXPECT_EQ(search_structure(q, points).point, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace mocaplabel::robust
