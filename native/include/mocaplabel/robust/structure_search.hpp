// Re-finding hidden markers of one segment among the free points of a frame
// from distances alone: each candidate must sit at the reference distance
// (within a tolerance) from the segment's markers already labeled and from
// the other markers chosen with it. Needs no prediction, so it works when a
// limb comes back somewhere else after a long occlusion.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace mocaplabel::robust {

struct StructureQuery {
  struct Known {
    int index;  // into the fit set
    Eigen::Vector3d position;
  };
  std::vector<Known> known;     // labeled markers of the fit set
  std::vector<int> missing;     // fit-set indices to find
  std::vector<int> free_points; // candidate rows of the frame's points
  const Eigen::MatrixXd* lengths = nullptr;  // fit-set reference distances
  int borrowed = -1;            // fit-set index of the parent segment's marker, or -1
  double tolerance = 0.02;      // metres, on every distance ...
  double slack = 0.08;          // ... plus this share of the distance (three times across the joint)
  int node_limit = 20000;       // bounds the search on crowded frames
};

struct StructureMatch {
  std::vector<int> point;       // per missing marker: frame row or -1
  std::vector<double> quality;  // per missing marker: 1 - mean squared normalised error, in (0, 1]
};

// Picks the assignment that labels the most missing markers, then has the
// least distance error. A marker is only labeled when at least two distances
// (one if its fit set has just two markers) support it.
StructureMatch search_structure(const StructureQuery& query, const Eigen::MatrixX3d& points);

}  // namespace mocaplabel::robust
