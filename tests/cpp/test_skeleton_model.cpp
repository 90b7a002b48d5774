#include <gtest/gtest.h>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"

using namespace mocaplabel;

namespace {

// pelvis > thigh > shank with two markers each, laid out along -z.
SkeletonModel leg_model() {
  MarkerSet set("leg", {"pelvis", "thigh", "shank"}, {-1, 0, 1}, {"P1", "P2", "T1", "T2", "S1", "S2"},
                {0, 0, 1, 1, 2, 2});
  Positions rest(6, 3);
  rest << 0, 0, 1.0, 0.2, 0, 1.0,  // pelvis
      0, 0, 0.6, 0.1, 0, 0.8,  // thigh: T2 is nearer the pelvis
      0, 0, 0.2, 0, 0.1, 0.4;  // shank: S2 is nearer the thigh
  return SkeletonModel(set, rest);
}

}  // namespace

TEST(SkeletonModel, TreeFollowsSegmentsAndNearestMarkers) {
  auto model = leg_model();
  const auto& parent = model.marker_parents();
  EXPECT_EQ(parent[0], -1);  // root anchor of the root segment
  EXPECT_EQ(parent[1], 0);
  EXPECT_EQ(parent[3], 0);  // thigh anchor T2 hangs from the nearest pelvis marker P1
  EXPECT_EQ(parent[2], 3);
  EXPECT_EQ(parent[5], 2);  // shank anchor S2 hangs from T1 (nearest to it)
  EXPECT_EQ(parent[4], 5);
  EXPECT_NEAR(model.rest_lengths()[1], 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(model.rest_lengths()[0], 0.0);
}

TEST(SkeletonModel, SegmentsWithoutMarkersAreSkipped) {
  MarkerSet set("s", {"root", "empty", "leaf"}, {-1, 0, 1}, {"R", "L"}, {0, 2});
  Positions rest(2, 3);
  rest << 0, 0, 0, 1, 0, 0;
  SkeletonModel model(set, rest);
  EXPECT_EQ(model.marker_parents()[1], 0);
  EXPECT_NEAR(model.rest_lengths()[1], 1.0, 1e-12);
}

TEST(MarkerSet, RejectsBadInput) {
  EXPECT_THROW(MarkerSet("x", {}, {}, {"a"}, {0}), InvalidArgument);
  EXPECT_THROW(MarkerSet("x", {"s"}, {-1}, {}, {}), InvalidArgument);
  EXPECT_THROW(MarkerSet("x", {"s"}, {-1}, {"a", "a"}, {0, 0}), InvalidArgument);
  EXPECT_THROW(MarkerSet("x", {"s"}, {-1}, {"a"}, {3}), InvalidArgument);
  EXPECT_THROW(MarkerSet("x", {"s", "t"}, {1, 0}, {"a"}, {0}), InvalidArgument);  // cycle
}

TEST(SkeletonModel, RejectsNonFiniteOrMissingRestPositions) {
  MarkerSet set("s", {"root"}, {-1}, {"a", "b"}, {0, 0});
  Positions rest(2, 3);
  rest << 0, 0, 0, 1, 0, std::nan("");
  EXPECT_THROW(SkeletonModel(set, rest), InvalidArgument);
  EXPECT_THROW(SkeletonModel(set, Positions(1, 3)), InvalidArgument);
}
