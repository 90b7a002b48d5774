// What the robust labeler knows about the body, derived once from the
// template (SkeletonModel): for each segment the markers that move with it
// ("fit set": its own markers plus the marker of the parent segment nearest
// to its anchor, so two-marker limb segments still fit a rigid pose), the
// segments in parent-first order, a reference shape per fit set, and the
// template's size. Reference shapes can later be replaced by the subject's
// own measured geometry.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mocaplabel/skeleton/skeleton_model.hpp"

namespace mocaplabel::robust {

struct FitSet {
  int segment = -1;
  std::vector<int> markers;  // the segment's own markers, then the borrowed one (if any)
  int own = 0;  // how many of `markers` belong to the segment
  // The own marker the borrowed one links to (the template's nearest pair
  // across the joint, SkeletonModel::marker_parents), -1 without a link.
  int anchor = -1;
  Eigen::MatrixX3d shape;  // reference positions of `markers` (template metres, any frame)
  Eigen::MatrixXd lengths;  // pairwise reference distances of `markers`
  // How far each distance across the joint was seen to vary about its length
  // in the take (empty until measured): a hip flexing moves the thigh
  // markers towards the ASIS by more than any share of the length.
  Eigen::MatrixXd spread;
};

// A reference distance from one marker to another that moves with it.
struct Neighbour {
  int marker;
  double length;
  bool across_joint;  // one of the two is a parent segment's marker: looser
  double spread = 0.0;  // measured variation of the distance (FitSet::spread), 0 when unknown
};

// How far a reference distance of `length` may stray on the subject: the
// one tolerance rule of every stage. `tolerance` (soft tissue, noise) plus
// `slack` times the length, three times that across a joint (RobustParams
// length_tolerance and length_slack, in metres). Metres.
double distance_tolerance(double length, bool across_joint, double tolerance, double slack);
// The same for a neighbour, and across a joint at least what the take
// showed the distance vary (Neighbour::spread).
double distance_tolerance(const Neighbour& n, double tolerance, double slack);

class BodyModel {
 public:
  explicit BodyModel(const SkeletonModel& model);

  int marker_count() const { return static_cast<int>(rest_.rows()); }
  const Eigen::MatrixX3d& rest() const { return rest_; }
  const std::vector<FitSet>& fit_sets() const { return fit_sets_; }  // parent-first order
  // Index into fit_sets() of each marker's own segment (-1 when it has none).
  const std::vector<int>& fit_set_of_marker() const { return fit_set_of_marker_; }
  // Per marker: every marker sharing a fit set with it, with the reference
  // distance (the constraints that re-find a hidden marker).
  const std::vector<std::vector<Neighbour>>& neighbours() const { return neighbours_; }
  // Markers of the root segments and their children (pelvis, thighs, torso
  // in a full-body set): the part whose pose varies least between standing,
  // walking and running, used to find the body's heading.
  const std::vector<int>& trunk_markers() const { return trunk_; }
  // Unit vector of the template's longest principal axis: its vertical for
  // any standing or moving body. The sign is arbitrary (initialisation tries both).
  const Eigen::Vector3d& long_axis() const { return long_axis_; }
  // Extent of the template along long_axis(): the subject's height, which
  // scales every gate and tolerance.
  double height() const { return height_; }
  // Median distance from a marker to its nearest other marker: how far apart
  // labels are, which bounds how loose a gate may be.
  double marker_spacing() const { return spacing_; }

  // Replaces the reference shape of fit set i (rows as in FitSet::markers);
  // its pairwise lengths follow from the shape.
  void set_shape(size_t i, const Eigen::MatrixX3d& shape);
  // Replaces shape and lengths of fit set i (lengths measured separately,
  // e.g. medians over many frames, while the shape is one good frame).
  // spread: FitSet::spread (may be empty).
  void set_geometry(size_t i, const Eigen::MatrixX3d& shape, const Eigen::MatrixXd& lengths,
                    const Eigen::MatrixXd& spread = Eigen::MatrixXd());
  // Scales every reference shape (and length) by s: a template of another size.
  void scale_shapes(double s);
  // The product of every scale_shapes factor: rest() times this is the subject's size.
  double scale() const { return scale_; }
  // Segments adjacent to fit set i (its parent's and its children's fit sets).
  const std::vector<size_t>& adjacent_sets(size_t i) const { return adjacent_[i]; }

 private:
  void build_neighbours();

  Eigen::MatrixX3d rest_;
  std::vector<FitSet> fit_sets_;
  std::vector<int> fit_set_of_marker_;
  std::vector<int> trunk_;
  std::vector<std::vector<Neighbour>> neighbours_;
  Eigen::Vector3d long_axis_ = Eigen::Vector3d::UnitZ();
  double height_ = 1.0;
  double spacing_ = 0.05;
  double scale_ = 1.0;
  std::vector<std::vector<size_t>> adjacent_;
};

}  // namespace mocaplabel::robust
