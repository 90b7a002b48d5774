// Re-finding hidden markers among the free points of a frame from distances
// alone: each candidate must sit at the reference distance (within a
// tolerance) from the labeled markers that move with it and from the other
// markers chosen with it. Needs no prediction, so it works when a limb comes
// back somewhere else after a long occlusion.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace mocaplabel::robust {

struct StructureQuery {
  struct Constraint {
    Eigen::Vector3d at;  // a labeled marker's point
    double length;  // reference distance to it
    double tolerance;  // allowed error of that distance
    // > 0: between assignments that label as many markers, this distance's
    // error on this scale also counts (a track's own prediction error is far
    // tighter than the hard tolerance); the reported quality keeps the
    // tolerance alone.
    double choice_scale = 0.0;
  };
  std::vector<std::vector<Constraint>> known;  // per missing marker
  // Between missing markers i and j: reference distance and tolerance
  // (tolerance <= 0: no constraint between them).
  Eigen::MatrixXd pair_length, pair_tolerance;
  std::vector<int> need;  // per missing marker: distances that must support it
  std::vector<int> free_points;  // candidate rows of the frame's points
  int node_limit = 20000;  // bounds the search on crowded frames
};

struct StructureMatch {
  std::vector<int> point;  // per missing marker: frame row or -1
  std::vector<double> quality;  // per missing marker: 1 - mean squared normalised error, in (0, 1]
};

// Picks the assignment that labels the most missing markers, then has the
// least distance error; a marker is labeled only when need[i] distances
// support it.
StructureMatch search_structure(const StructureQuery& query, const Eigen::MatrixX3d& points);

}  // namespace mocaplabel::robust
