#include "robust/rigid_fit.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace mocaplabel::robust {

RigidTransform fit_rigid(const Eigen::MatrixX3d& src, const Eigen::MatrixX3d& dst, const std::vector<double>& weights,
                         bool with_scale) {
  RigidTransform t;
  const Eigen::Index n = src.rows();
  if (n == 0) return t;
  auto w = [&](Eigen::Index i) { return weights.empty() ? 1.0 : weights[static_cast<size_t>(i)]; };
  double wsum = 0.0;
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), cd = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    wsum += w(i);
    cs += w(i) * src.row(i).transpose();
    cd += w(i) * dst.row(i).transpose();
  }
  if (wsum <= 0.0) return t;
  cs /= wsum;
  cd /= wsum;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  double var_src = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d a = src.row(i).transpose() - cs;
    const Eigen::Vector3d b = dst.row(i).transpose() - cd;
    h += w(i) * b * a.transpose();
    var_src += w(i) * a.squaredNorm();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  // Reflections are not poses: flip the weakest axis when det would be -1.
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(2, 2) = -1.0;
  t.rotation = svd.matrixU() * d * svd.matrixV().transpose();
  if (with_scale && var_src > 0.0) {
    const Eigen::Vector3d s = svd.singularValues();
    t.scale = (s(0) * d(0, 0) + s(1) * d(1, 1) + s(2) * d(2, 2)) / var_src;
    if (t.scale <= 0.0) t.scale = 1.0;
  }
  t.translation = cd - t.scale * (t.rotation * cs);
  return t;
}

double similarity_residual(const Eigen::MatrixX3d& shape, const Eigen::MatrixX3d& seen) {
  const RigidTransform t = fit_rigid(shape, seen, {}, true);
  double r = 0.0;
  for (Eigen::Index k = 0; k < shape.rows(); ++k)
    r += (t.apply(shape.row(k).transpose()) - seen.row(k).transpose()).squaredNorm();
  return r;
}

}  // namespace mocaplabel::robust
