// Least-squares rigid (optionally similarity) fit of corresponding point sets
// (Kabsch / Umeyama): how the robust labeler moves a segment's reference
// shape onto the markers it sees, to predict the ones it does not.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace mocaplabel::robust {

struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
};

// Finds T minimising sum_i w_i |T(src_i) - dst_i|^2 over proper rotations
// (det +1), translations and, when with_scale, one uniform scale. src and
// dst are n x 3 with matching rows; weights may be empty (all 1). Fewer than
// three non-degenerate points leave a rotation about their line free: the
// result is then one of the equally good rotations. n == 0 gives the identity.
RigidTransform fit_rigid(const Eigen::MatrixX3d& src, const Eigen::MatrixX3d& dst, const std::vector<double>& weights,
                         bool with_scale = false);

// Sum of squared distances left after the best similarity fit (rotation,
// translation, uniform scale) of shape onto seen (n x 3, matching rows): how
// well a segment's shape, at any size, explains what the labels say it sees.
double similarity_residual(const Eigen::MatrixX3d& shape, const Eigen::MatrixX3d& seen);

}  // namespace mocaplabel::robust
