#include "mocaplabel/robust/initialisation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "mocaplabel/robust/assignment.hpp"
#include "mocaplabel/robust/rigid_fit.hpp"

namespace mocaplabel::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::MatrixXd squared_distances(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  Eigen::MatrixXd d(a.rows(), b.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.rows(); ++j) d(i, j) = (a.row(i) - b.row(j)).squaredNorm();
  return d;
}

// Mean truncated squared residual of the optimal assignment, over gate^2.
double assignment_cost(const Eigen::MatrixX3d& predicted, const Eigen::MatrixX3d& points, double gate,
                       std::vector<int>* assigned) {
  const double g2 = gate * gate;
  double total = 0.0;
  auto a = solve_assignment(squared_distances(predicted, points), g2, &total);
  if (assigned) *assigned = std::move(a);
  return total / (static_cast<double>(predicted.rows()) * g2);
}

Eigen::MatrixX3d place(const Eigen::MatrixX3d& shape, const Eigen::Matrix3d& r, const Eigen::Vector3d& at) {
  Eigen::MatrixX3d out = shape * r.transpose();
  out.rowwise() += at.transpose();
  return out;
}

// Pose of every marker's segment from the markers assigned so far; segments
// with fewer than three assigned markers in their fit set keep their parent's pose.
Eigen::MatrixX3d articulated_prediction(const BodyModel& body, const RigidTransform& whole,
                                        const Eigen::MatrixX3d& points, const std::vector<int>& assigned) {
  const auto& rest = body.rest();
  const auto& sets = body.fit_sets();
  const auto& set_of = body.fit_set_of_marker();
  std::vector<RigidTransform> pose(sets.size(), whole);
  Eigen::MatrixX3d pred(rest.rows(), 3);
  for (Eigen::Index m = 0; m < rest.rows(); ++m) pred.row(m) = whole.apply(rest.row(m).transpose()).transpose();
  for (size_t f = 0; f < sets.size(); ++f) {
    const auto& set = sets[f];
    RigidTransform inherited = whole;
    if (static_cast<int>(set.markers.size()) > set.own) {
      const int parent_set = set_of[set.markers.back()];
      if (parent_set >= 0 && static_cast<size_t>(parent_set) < f) inherited = pose[parent_set];
    }
    std::vector<int> rows;
    for (int m : set.markers)
      if (assigned[m] >= 0) rows.push_back(m);
    pose[f] = inherited;
    if (rows.size() >= 3) {
      Eigen::MatrixX3d src(static_cast<Eigen::Index>(rows.size()), 3), dst(src.rows(), 3);
      for (size_t i = 0; i < rows.size(); ++i) {
        src.row(static_cast<Eigen::Index>(i)) = whole.scale * rest.row(rows[i]);
        dst.row(static_cast<Eigen::Index>(i)) = points.row(assigned[rows[i]]);
      }
      RigidTransform t = fit_rigid(src, dst, {});
      t.scale = whole.scale;
      pose[f] = t;
    }
    for (int i = 0; i < set.own; ++i) {
      const int m = set.markers[static_cast<size_t>(i)];
      pred.row(m) = pose[f].apply(rest.row(m).transpose()).transpose();
    }
  }
  return pred;
}

}  // namespace

double search_yaw(const Eigen::MatrixX3d& upright_template, const Eigen::MatrixX3d& points, const Eigen::Vector3d& up,
                  double gate, double* cost) {
  const Eigen::Vector3d centre = points.colwise().mean().transpose();
  auto cost_at = [&](double yaw) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, up).toRotationMatrix();
    return assignment_cost(place(upright_template, r, centre), points, gate, nullptr);
  };
  // A 15 degree grid cannot step over the basin of a body-sized template;
  // halving steps then settle to about a degree.
  double step = kPi / 12.0;
  double best_yaw = 0.0, best = cost_at(0.0);
  for (int k = 1; k < 24; ++k) {
    const double c = cost_at(k * step);
    if (c < best) best = c, best_yaw = k * step;
  }
  for (int round = 0; round < 4; ++round) {
    step *= 0.5;
    for (double yaw : {best_yaw - step, best_yaw + step}) {
      const double c = cost_at(yaw);
      if (c < best) best = c, best_yaw = yaw;
    }
  }
  if (cost) *cost = best;
  return best_yaw;
}

InitResult initialise_frame(const BodyModel& body, const Eigen::MatrixX3d& points, const Eigen::Vector3d& up,
                            double gate) {
  InitResult out;
  const Eigen::Index n_markers = body.rest().rows();
  out.point_of_marker.assign(static_cast<size_t>(n_markers), -1);
  out.fitted = Eigen::MatrixX3d::Zero(n_markers, 3);
  if (points.rows() < 3) return out;

  const Eigen::RowVector3d rest_mean = body.rest().colwise().mean();
  const Eigen::MatrixX3d centred = body.rest().rowwise() - rest_mean;
  const Eigen::VectorXd heights = points * up;
  const double extent = heights.maxCoeff() - heights.minCoeff();
  const double scale = std::clamp(extent / body.height(), 0.5, 2.0);
  const Eigen::Vector3d centre = points.colwise().mean().transpose();

  // The template's long axis is vertical but its sign is unknown: try both.
  double best = 2.0;
  RigidTransform whole;
  for (double sign : {1.0, -1.0}) {
    const Eigen::Matrix3d upright =
        Eigen::Quaterniond::FromTwoVectors(sign * body.long_axis(), up).toRotationMatrix();
    for (double s : {scale * 0.95, scale * 1.05}) {
      const Eigen::MatrixX3d shape = s * (centred * upright.transpose());
      double c = 1.0;
      const double yaw = search_yaw(shape, points, up, gate * s, &c);
      if (c < best) {
        best = c;
        whole.rotation = Eigen::AngleAxisd(yaw, up).toRotationMatrix() * upright;
        whole.scale = s;
        whole.translation = centre - s * (whole.rotation * rest_mean.transpose());
      }
    }
  }

  // Articulated ICP: assign, refit the whole body, then each segment from the
  // markers it holds; the gate tightens once the pose is roughly right.
  std::vector<int> assigned(static_cast<size_t>(n_markers), -1);
  Eigen::MatrixX3d pred(n_markers, 3);
  for (Eigen::Index m = 0; m < n_markers; ++m) pred.row(m) = whole.apply(body.rest().row(m).transpose()).transpose();
  const double final_gate = gate * whole.scale;
  for (int it = 0; it < 10; ++it) {
    const double g = it < 4 ? 2.0 * final_gate : final_gate;
    assignment_cost(pred, points, g, &assigned);
    if (it < 4) {
      std::vector<int> rows;
      for (Eigen::Index m = 0; m < n_markers; ++m)
        if (assigned[m] >= 0) rows.push_back(static_cast<int>(m));
      if (rows.size() >= 3) {
        Eigen::MatrixX3d src(static_cast<Eigen::Index>(rows.size()), 3), dst(src.rows(), 3);
        for (size_t i = 0; i < rows.size(); ++i) {
          src.row(static_cast<Eigen::Index>(i)) = body.rest().row(rows[i]);
          dst.row(static_cast<Eigen::Index>(i)) = points.row(assigned[rows[i]]);
        }
        RigidTransform t = fit_rigid(src, dst, {}, true);
        if (t.scale > 0.5 * scale && t.scale < 2.0 * scale) whole = t;
      }
    }
    pred = articulated_prediction(body, whole, points, assigned);
  }
  out.cost = assignment_cost(pred, points, final_gate, &assigned);
  out.point_of_marker = assigned;
  out.fitted = pred;
  out.scale = whole.scale;
  for (int a : assigned) out.assigned += a >= 0 ? 1 : 0;
  return out;
}

}  // namespace mocaplabel::robust
