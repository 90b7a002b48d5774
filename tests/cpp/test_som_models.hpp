// Small skeleton models and rigid motions shared by the SOM's C++ tests.
#pragma once

#include <random>

#include <Eigen/Geometry>

#include "mocaplabel/skeleton/skeleton_model.hpp"

namespace som_test {

using mocaplabel::MarkerSet;
using mocaplabel::Positions;
using mocaplabel::SkeletonModel;

// A 21-marker figure in a T-pose (x to the left, y forward, z up, metres),
// with a few asymmetric markers (LFHD, LFIN) as real marker sets have.
inline SkeletonModel figure() {
  MarkerSet set(
      "figure",
      {"pelvis", "torso", "head", "uarm_l", "farm_l", "uarm_r", "farm_r", "thigh_l", "shank_l", "thigh_r", "shank_r"},
      {-1, 0, 1, 1, 3, 1, 5, 0, 7, 0, 9},
      {"LASI", "RASI", "SACR", "STRN", "C7",   "LSHO", "RSHO", "HEAD", "LFHD", "LELB", "LWRI",
       "LFIN", "RELB", "RWRI", "LKNE", "LANK", "LTOE", "RKNE", "RANK", "RTOE", "RFIN"},
      {0, 0, 0, 1, 1, 1, 1, 2, 2, 3, 4, 4, 5, 6, 7, 8, 8, 9, 10, 10, 6});
  Positions rest(21, 3);
  rest << 0.12, 0.08, 1.00, -0.12, 0.08, 1.00, 0.0, -0.10, 1.02,  // pelvis
      0.0, 0.10, 1.35, 0.0, -0.08, 1.50, 0.18, 0.0, 1.48, -0.18, 0.0, 1.48,  // torso
      0.0, 0.02, 1.72, 0.06, 0.09, 1.65,  // head
      0.48, 0.0, 1.46, 0.75, 0.0, 1.45, 0.85, 0.01, 1.45,  // left arm
      -0.48, 0.0, 1.46, -0.75, 0.0, 1.45,  // right arm
      0.10, 0.05, 0.55, 0.10, -0.02, 0.10, 0.11, 0.15, 0.03,  // left leg
      -0.10, 0.05, 0.55, -0.10, -0.02, 0.10, -0.11, 0.15, 0.03,  // right leg
      -0.83, 0.02, 1.44;  // RFIN
  return SkeletonModel(set, rest);
}

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// rows of p mapped by x -> R x + t
inline Positions transformed(const Positions& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Positions out = p * R.transpose();
  out.rowwise() += t.transpose();
  return out;
}

}  // namespace som_test
