// The small stick figure shared by the robust labeler's C++ tests.
#pragma once

#include "mocaplabel/skeleton/skeleton_model.hpp"

namespace robust_test {

using mocaplabel::MarkerSet;
using mocaplabel::Positions;
using mocaplabel::SkeletonModel;

// Z up, 1.8 m: pelvis, torso, head, two legs, two arms. The markers are placed
// asymmetrically so every heading is distinguishable, except the pelvis p1/p2,
// which mirror each other about x = 0 (only the signs of tetrahedra tell them).
inline SkeletonModel figure() {
  MarkerSet set("fig", {"pelvis", "torso", "head", "thigh_l", "thigh_r", "arm_l", "arm_r"}, {-1, 0, 1, 0, 0, 1, 1},
                {"p1", "p2", "p3", "t1", "t2", "t3", "h1", "h2", "h3", "tl1", "tl2", "tl3", "tr1", "tr2", "tr3", "al1",
                 "al2", "ar1", "ar2"},
                {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4, 5, 5, 6, 6});
  Positions rest(19, 3);
  rest << 0.12, 0.08, 1.0, -0.12, 0.08, 1.0, 0.0, -0.1, 1.05,  // pelvis
      0.0, 0.1, 1.35, 0.18, -0.02, 1.45, -0.18, -0.02, 1.45,     // torso
      0.07, 0.05, 1.7, -0.07, 0.05, 1.7, 0.0, -0.02, 1.8,        // head
      -0.1, 0.06, 0.8, -0.14, 0.0, 0.6, -0.1, -0.06, 0.45,       // thigh_l
      0.1, 0.06, 0.8, 0.14, 0.0, 0.62, 0.1, -0.05, 0.42,         // thigh_r
      -0.25, 0.0, 1.25, -0.28, 0.04, 1.0,                        // arm_l
      0.25, 0.0, 1.25, 0.28, 0.04, 1.0;                          // arm_r
  return SkeletonModel(set, rest);
}

}  // namespace robust_test
