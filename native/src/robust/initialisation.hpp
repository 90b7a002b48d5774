// Finding the body in one frame without any history: the template's long axis
// is laid along the take's up and along each principal axis of the frame's
// points (both ways round), scaled to the points' extent along it, searched
// over the full circle about it by optimal-assignment cost, then refined
// segment by segment (articulated ICP), so no T-pose, facing direction,
// orientation (standing, lying, upside down) or place in the volume is assumed.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "robust/body_model.hpp"
#include "robust/frame_points.hpp"

namespace mocaplabel::robust {

struct InitResult {
  std::vector<int> point_of_marker;  // per marker: row of the frame's points, or -1
  Eigen::MatrixX3d fitted;  // per marker: fitted position (metres)
  double scale = 1.0;  // subject size / template size
  double cost = 1.0;  // mean truncated squared residual / gate^2, in [0, 1]
  int assigned = 0;
};

// How well a frame's labels fit the body, as InitResult::cost: each
// segment's rigid fit to its labeled points (its markers' rows of pred where
// it has too few labeled). fp: the frame's present points; row: the frame's
// labels per slot (-1 = none).
double labels_structure_cost(const BodyModel& body, const FramePoints& fp, const std::int32_t* row,
                             const Eigen::MatrixX3d& pred, double gate);

// points: the frame's present points (n x 3); up: unit vertical of the take
// (one of the axes tried, the first).
// gate: residual (metres, at template scale) beyond which a point is not
// taken as a marker. Returns cost 1 and nothing assigned when n < 3.
InitResult initialise_frame(const BodyModel& body, const Eigen::MatrixX3d& points, const Eigen::Vector3d& up,
                            double gate);

// The best of a coarse grid of turns about `up` (any unit axis) then a
// refinement, for a rigid template: exposed for tests. Returns the turn
// (radians, about `up`) and writes its cost.
double search_yaw(const Eigen::MatrixX3d& upright_template, const Eigen::MatrixX3d& points, const Eigen::Vector3d& up,
                  double gate, double* cost);

}  // namespace mocaplabel::robust
