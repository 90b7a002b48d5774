#include "mocaplabel/som/pca_init.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {
namespace {

// Extents below this (metres) are treated as a flat direction.
constexpr double kFlat = 1e-9;
// Weiszfeld's iteration: stop after this many steps or a step below the
// tolerance (metres); a point nearer than kCoincident to the estimate is skipped.
constexpr int kMedianIterations = 200;
constexpr double kMedianTolerance = 1e-10;
constexpr double kCoincident = 1e-12;

// The geometric median (the point with the smallest sum of distances to the
// set), by Weiszfeld's iteration from the mean. Like the per-coordinate median
// it ignores a few stray points, but unlike it, it turns with the cloud, so the
// initialisation of a rotated cloud is the rotated initialisation.
Eigen::RowVector3d geometric_median(const Positions& pts) {
  Eigen::RowVector3d y = pts.colwise().mean();
  for (int iteration = 0; iteration < kMedianIterations; ++iteration) {
    Eigen::RowVector3d weighted = Eigen::RowVector3d::Zero();
    double weights = 0.0;
    for (Index i = 0; i < pts.rows(); ++i) {
      const double d = (pts.row(i) - y).norm();
      if (d < kCoincident) continue;  // a point at the estimate has no direction
      weighted += pts.row(i) / d;
      weights += 1.0 / d;
    }
    if (weights == 0.0) break;
    const Eigen::RowVector3d next = weighted / weights;
    const double step = (next - y).norm();
    y = next;
    if (step < kMedianTolerance) break;
  }
  return y;
}

// A point set's median and principal axes (columns), ordered by extent.
struct PrincipalFrame {
  Eigen::RowVector3d centre;
  Eigen::Matrix3d axes;
  Eigen::Vector3d extents;
};

PrincipalFrame principal_frame(const Positions& pts) {
  PrincipalFrame f;
  f.centre = geometric_median(pts);
  const Positions centred = pts.rowwise() - f.centre;
  const Eigen::Matrix3d scatter = centred.transpose() * centred / static_cast<double>(pts.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  // Eigen (like NumPy's eigh) sorts ascending; start from the largest variance.
  Eigen::Matrix3d by_variance = eig.eigenvectors().rowwise().reverse();
  // A canonical sign (largest component positive) only makes the result
  // independent of the solver; the sign search below does the real work.
  for (int k = 0; k < 3; ++k) {
    Eigen::Index big = 0;
    by_variance.col(k).cwiseAbs().maxCoeff(&big);
    if (by_variance(big, k) < 0) by_variance.col(k) *= -1.0;
  }
  const Positions projected = centred * by_variance;
  Eigen::Vector3d extent = (projected.colwise().maxCoeff() - projected.colwise().minCoeff()).transpose();
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return extent(a) > extent(b); });
  for (int k = 0; k < 3; ++k) {
    f.axes.col(k) = by_variance.col(order[k]);
    f.extents(k) = extent(order[k]);
  }
  return f;
}

// Per model axis k, the cloud's extent along axis pairing[k] over the model's
// extent along k. A flat direction of either set carries no scale: it takes
// the mean scale of the others (1 when all are flat, e.g. a single point).
Eigen::Vector3d axis_scales(const Eigen::Vector3d& model_extents, const Eigen::Vector3d& cloud_extents,
                            const std::array<int, 3>& pairing) {
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();
  std::array<bool, 3> valid{};
  double sum = 0.0;
  int n_valid = 0;
  for (int k = 0; k < 3; ++k) {
    const double c = cloud_extents(pairing[k]), m = model_extents(k);
    valid[k] = c > kFlat && m > kFlat;
    if (valid[k]) scale(k) = c / m, sum += scale(k), ++n_valid;
  }
  for (int k = 0; k < 3; ++k)
    if (!valid[k]) scale(k) = n_valid > 0 ? sum / n_valid : 1.0;
  return scale;
}

}  // namespace

double mean_nearest_distance(const Positions& a, const Positions& b) {
  auto one_way = [](const Positions& from, const Positions& to) {
    double sum = 0.0;
    for (Index i = 0; i < from.rows(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (Index j = 0; j < to.rows(); ++j) best = std::min(best, (from.row(i) - to.row(j)).squaredNorm());
      sum += std::sqrt(best);
    }
    return sum / static_cast<double>(from.rows());
  };
  return one_way(a, b) + one_way(b, a);
}

Positions som_initialise(const SkeletonModel& model, const Positions& cloud) {
  if (cloud.rows() == 0) throw InvalidArgument("cannot initialise the SOM from a frame without points");
  if (!cloud.allFinite()) throw InvalidArgument("the initialisation cloud has non-finite coordinates");
  if (model.marker_count() == 0) throw InvalidArgument("the skeleton model has no markers");
  const PrincipalFrame fc = principal_frame(cloud);
  const PrincipalFrame fm = principal_frame(model.rest());

  // The paper pairs the axes by extent order. When two extents are close
  // that order is a coin toss (a T-pose spans about its height, and one hidden
  // hand marker swaps them), so every pairing of model axes with cloud axes is
  // a candidate, the extent order first.
  // PCA axes also have arbitrary sign, so each pairing is only known up to a
  // flip per axis. Mappings with negative determinant would mirror the model
  // and swap left and right, so only the four flips that keep the mapping a
  // proper rotation are candidates. The candidate that fits the cloud best
  // (smallest symmetric mean nearest-neighbour distance) wins, the first on a
  // tie.
  const Positions local = (model.rest().rowwise() - fm.centre) * fm.axes;
  Positions best;
  double best_fit = std::numeric_limits<double>::infinity();
  std::array<int, 3> pairing{0, 1, 2};  // model axis k -> cloud axis pairing[k]
  do {
    const Eigen::Vector3d scale = axis_scales(fm.extents, fc.extents, pairing);
    Eigen::Matrix3d to_cloud;  // column k: the cloud axis model axis k goes to
    for (int k = 0; k < 3; ++k) to_cloud.col(k) = fc.axes.col(pairing[k]);
    const double handedness = to_cloud.determinant() * fm.axes.determinant();
    for (int bits = 0; bits < 8; ++bits) {
      const Eigen::Vector3d flip(bits & 1 ? -1.0 : 1.0, bits & 2 ? -1.0 : 1.0, bits & 4 ? -1.0 : 1.0);
      if (flip.prod() * handedness < 0) continue;
      Positions candidate =
          (local * (scale.cwiseProduct(flip)).asDiagonal() * to_cloud.transpose()).rowwise() + fc.centre;
      const double fit = mean_nearest_distance(cloud, candidate);
      if (fit < best_fit) best_fit = fit, best = std::move(candidate);
    }
  } while (std::next_permutation(pairing.begin(), pairing.end()));
  return best;
}

}  // namespace mocaplabel
