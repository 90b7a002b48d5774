// A marker set: named markers, each on one body segment, and the segment
// hierarchy (a forest; normally one tree rooted at the pelvis).
#pragma once

#include <string>
#include <vector>

namespace mocaplabel {

class MarkerSet {
 public:
  MarkerSet() = default;
  // segment_parents[i] is the index of segment i's parent, -1 for a root.
  // marker_segments[j] is the index of marker j's segment. Throws
  // InvalidArgument on empty sets, duplicate names, cycles or bad indices.
  MarkerSet(std::string name, std::vector<std::string> segment_names, std::vector<int> segment_parents,
            std::vector<std::string> marker_names, std::vector<int> marker_segments);

  const std::string& name() const { return name_; }
  const std::vector<std::string>& segment_names() const { return segment_names_; }
  const std::vector<int>& segment_parents() const { return segment_parents_; }
  const std::vector<std::string>& marker_names() const { return marker_names_; }
  const std::vector<int>& marker_segments() const { return marker_segments_; }
  int marker_count() const { return static_cast<int>(marker_names_.size()); }
  int segment_count() const { return static_cast<int>(segment_names_.size()); }
  // Index of a marker by name, -1 when the set has no such marker.
  int marker_index(const std::string& marker) const;
  // Markers on each segment, in marker order.
  std::vector<std::vector<int>> markers_by_segment() const;

 private:
  std::string name_;
  std::vector<std::string> segment_names_;
  std::vector<int> segment_parents_;
  std::vector<std::string> marker_names_;
  std::vector<int> marker_segments_;
};

}  // namespace mocaplabel
