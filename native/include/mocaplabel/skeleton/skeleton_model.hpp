// The reference skeleton model: a marker set with a rest position per marker
// (metres), and the marker tree the SOM works on, derived from the segment
// hierarchy.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mocaplabel/skeleton/marker_set.hpp"

namespace mocaplabel {

using Positions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

class SkeletonModel {
 public:
  SkeletonModel() = default;
  // rest has one row per marker of the set. Throws InvalidArgument when the
  // sizes differ, a position is not finite, or the markers do not span
  // kMinExtent (no markers, or all at one point).
  SkeletonModel(MarkerSet markers, Positions rest);
  static constexpr double kMinExtent = 0.001;  // metres from the markers' mean to the farthest

  const MarkerSet& marker_set() const { return markers_; }
  const Positions& rest() const { return rest_; }
  int marker_count() const { return markers_.marker_count(); }

  // The marker tree. Within a segment, the marker nearest to the parent
  // segment's markers is the segment's anchor and the others hang from it;
  // an anchor hangs from the nearest marker of the nearest ancestor segment
  // that has markers. Roots have parent -1. Rest positions decide "nearest",
  // so the tree follows the body rather than the file's marker order.
  const std::vector<int>& marker_parents() const { return parents_; }
  // Rest distance from each marker to its tree parent (0 for roots).
  const std::vector<double>& rest_lengths() const { return rest_lengths_; }

 private:
  void build_tree();

  MarkerSet markers_;
  Positions rest_;
  std::vector<int> parents_;
  std::vector<double> rest_lengths_;
};

}  // namespace mocaplabel
