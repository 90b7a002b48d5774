#include "robust/body_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace mocaplabel::robust {
namespace {

Eigen::MatrixXd pair_lengths(const Eigen::MatrixX3d& shape) {
  const Eigen::Index n = shape.rows();
  Eigen::MatrixXd d(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) d(a, b) = (shape.row(a) - shape.row(b)).norm();
  return d;
}

// Segments so that every parent comes before its children.
std::vector<int> parent_first(const std::vector<int>& parents) {
  const int n = static_cast<int>(parents.size());
  std::vector<int> depth(n, 0);
  for (int s = 0; s < n; ++s)
    for (int a = parents[s]; a != -1; a = parents[a]) ++depth[s];
  std::vector<int> order(n);
  for (int s = 0; s < n; ++s) order[s] = s;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[a] < depth[b]; });
  return order;
}

}  // namespace

BodyModel::BodyModel(const SkeletonModel& model) : rest_(model.rest()) {
  const int n_markers = model.marker_count();
  const auto& marker_parent = model.marker_parents();
  const auto& marker_segment = model.marker_set().marker_segments();
  const auto by_segment = model.marker_set().markers_by_segment();
  fit_set_of_marker_.assign(n_markers, -1);
  for (int s : parent_first(model.marker_set().segment_parents())) {
    const auto& own = by_segment[s];
    if (own.empty()) continue;
    FitSet f;
    f.segment = s;
    f.markers = own;
    f.own = static_cast<int>(own.size());
    for (int m : own) {
      const int p = marker_parent[m];
      if (p >= 0 && marker_segment[p] != s) {
        f.markers.push_back(p);  // the anchor's link into the parent segment
        f.anchor = m;
        break;
      }
    }
    f.shape.resize(static_cast<Eigen::Index>(f.markers.size()), 3);
    for (size_t i = 0; i < f.markers.size(); ++i) f.shape.row(static_cast<Eigen::Index>(i)) = rest_.row(f.markers[i]);
    f.lengths = pair_lengths(f.shape);
    for (int m : own) fit_set_of_marker_[m] = static_cast<int>(fit_sets_.size());
    fit_sets_.push_back(std::move(f));
  }

  build_neighbours();
  adjacent_.assign(fit_sets_.size(), {});
  for (size_t c = 0; c < fit_sets_.size(); ++c) {
    if (static_cast<int>(fit_sets_[c].markers.size()) == fit_sets_[c].own) continue;
    const int p = fit_set_of_marker_[static_cast<size_t>(fit_sets_[c].markers.back())];
    if (p < 0) continue;
    adjacent_[c].push_back(static_cast<size_t>(p));
    adjacent_[static_cast<size_t>(p)].push_back(c);
  }

  // Depth of each segment below its root, counting only segments with markers.
  const auto& seg_parent = model.marker_set().segment_parents();
  for (int m = 0; m < n_markers; ++m) {
    int depth = 0;
    for (int a = seg_parent[marker_segment[m]]; a != -1; a = seg_parent[a])
      if (!by_segment[a].empty()) ++depth;
    if (depth <= 1) trunk_.push_back(m);
  }
  if (trunk_.size() < 3) {
    trunk_.resize(static_cast<size_t>(n_markers));
    for (int m = 0; m < n_markers; ++m) trunk_[m] = m;
  }

  const Eigen::RowVector3d mean = rest_.colwise().mean();
  const Eigen::MatrixX3d centred = rest_.rowwise() - mean;
  if (n_markers >= 2) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(centred.transpose() * centred);
    long_axis_ = eig.eigenvectors().col(2).normalized();
  }
  const Eigen::VectorXd along = centred * long_axis_;
  height_ = std::max(along.maxCoeff() - along.minCoeff(), 1e-3);

  std::vector<double> nearest;
  for (int a = 0; a < n_markers; ++a) {
    double best = std::numeric_limits<double>::infinity();
    for (int b = 0; b < n_markers; ++b)
      if (a != b) best = std::min(best, (rest_.row(a) - rest_.row(b)).norm());
    if (std::isfinite(best)) nearest.push_back(best);
  }
  if (!nearest.empty()) {
    std::nth_element(nearest.begin(), nearest.begin() + static_cast<long>(nearest.size() / 2), nearest.end());
    spacing_ = std::max(nearest[nearest.size() / 2], 1e-3);
  }
}

void BodyModel::build_neighbours() {
  neighbours_.assign(static_cast<size_t>(rest_.rows()), {});
  for (const auto& f : fit_sets_)
    for (size_t a = 0; a < f.markers.size(); ++a)
      for (size_t b = 0; b < f.markers.size(); ++b) {
        if (a == b) continue;
        const bool joint = static_cast<int>(a) >= f.own || static_cast<int>(b) >= f.own;
        const auto ia = static_cast<Eigen::Index>(a), ib = static_cast<Eigen::Index>(b);
        const double spread = f.spread.rows() == f.lengths.rows() && f.spread.size() > 0 ? f.spread(ia, ib) : 0.0;
        neighbours_[static_cast<size_t>(f.markers[a])].push_back({f.markers[b], f.lengths(ia, ib), joint, spread});
      }
}

double distance_tolerance(double length, bool across_joint, double tolerance, double slack) {
  return tolerance + slack * length * (across_joint ? 3.0 : 1.0);
}

double distance_tolerance(const Neighbour& n, double tolerance, double slack) {
  const double loose = distance_tolerance(n.length, n.across_joint, tolerance, slack);
  // Across a joint the take itself shows how far the distance moves with the
  // joint's angle (measured from the first sweep's confident labels).
  return n.across_joint ? std::max(loose, tolerance + n.spread) : loose;
}

void BodyModel::set_shape(size_t i, const Eigen::MatrixX3d& shape) {
  fit_sets_[i].shape = shape;
  fit_sets_[i].lengths = pair_lengths(shape);
  build_neighbours();
}

void BodyModel::set_geometry(size_t i, const Eigen::MatrixX3d& shape, const Eigen::MatrixXd& lengths,
                             const Eigen::MatrixXd& spread) {
  fit_sets_[i].shape = shape;
  fit_sets_[i].lengths = lengths;
  fit_sets_[i].spread = spread;
  build_neighbours();
}

void BodyModel::scale_shapes(double s) {
  for (auto& f : fit_sets_) {
    f.shape *= s;
    f.lengths *= s;
  }
  height_ *= s;
  spacing_ *= s;
  scale_ *= s;
  build_neighbours();
}

}  // namespace mocaplabel::robust
