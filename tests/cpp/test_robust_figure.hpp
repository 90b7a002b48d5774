// The small stick figure and the random rigid poses shared by the robust
// labeler's C++ tests.
#pragma once

#include <random>

#include <Eigen/Geometry>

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
      0.0, 0.1, 1.35, 0.18, -0.02, 1.45, -0.18, -0.02, 1.45,  // torso
      0.07, 0.05, 1.7, -0.07, 0.05, 1.7, 0.0, -0.02, 1.8,  // head
      -0.1, 0.06, 0.8, -0.14, 0.0, 0.6, -0.1, -0.06, 0.45,  // thigh_l
      0.1, 0.06, 0.8, 0.14, 0.0, 0.62, 0.1, -0.05, 0.42,  // thigh_r
      -0.25, 0.0, 1.25, -0.28, 0.04, 1.0,  // arm_l
      0.25, 0.0, 1.25, 0.28, 0.04, 1.0;  // arm_r
  return SkeletonModel(set, rest);
}

// One frame of a rigid body seen anew: `rest` turned about Z by a random
// angle, moved in the ground plane by up to `place` metres, and `sigma`
// metres of noise on every coordinate (rows as in rest; the draws: angle,
// x, y, then the noise row by row).
inline Eigen::MatrixX3d random_rigid_pose(const Eigen::MatrixX3d& rest, std::mt19937& rng, double sigma, double place) {
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), offset(-place, place);
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double dx = offset(rng), dy = offset(rng);
  const Eigen::Vector3d shift(dx, dy, 0.0);
  Eigen::MatrixX3d out(rest.rows(), 3);
  for (Eigen::Index r = 0; r < rest.rows(); ++r) {
    out.row(r) = (turn * rest.row(r).transpose() + shift).transpose();
    for (int c = 0; c < 3; ++c) out(r, c) += noise(rng);
  }
  return out;
}

}  // namespace robust_test
