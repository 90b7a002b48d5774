#include "mocaplabel/skeleton/marker_set.hpp"

#include <unordered_set>
#include <utility>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {
namespace {

void require_unique(const std::vector<std::string>& names, const char* what) {
  std::unordered_set<std::string> seen;
  for (const auto& n : names) {
    if (n.empty()) throw InvalidArgument(std::string("a ") + what + " has an empty name");
    if (!seen.insert(n).second) throw InvalidArgument(std::string("duplicate ") + what + " name '" + n + "'");
  }
}

}  // namespace

MarkerSet::MarkerSet(std::string name, std::vector<std::string> segment_names, std::vector<int> segment_parents,
                     std::vector<std::string> marker_names, std::vector<int> marker_segments)
    : name_(std::move(name)),
      segment_names_(std::move(segment_names)),
      segment_parents_(std::move(segment_parents)),
      marker_names_(std::move(marker_names)),
      marker_segments_(std::move(marker_segments)) {
  if (segment_names_.empty()) throw InvalidArgument("the marker set has no segments");
  if (marker_names_.empty()) throw InvalidArgument("the marker set has no markers");
  if (segment_parents_.size() != segment_names_.size())
    throw InvalidArgument("segment parents and segment names differ in length");
  if (marker_segments_.size() != marker_names_.size())
    throw InvalidArgument("marker segments and marker names differ in length");
  require_unique(segment_names_, "segment");
  require_unique(marker_names_, "marker");
  const int n = segment_count();
  for (int s = 0; s < n; ++s) {
    int p = segment_parents_[s];
    if (p < -1 || p >= n) throw InvalidArgument("segment '" + segment_names_[s] + "' has an unknown parent");
    // Walking up from every segment must end at a root within n steps.
    int steps = 0;
    for (int a = p; a != -1; a = segment_parents_[a]) {
      if (++steps > n) throw InvalidArgument("the segment hierarchy has a cycle through '" + segment_names_[s] + "'");
    }
  }
  for (size_t m = 0; m < marker_names_.size(); ++m) {
    int s = marker_segments_[m];
    if (s < 0 || s >= n) throw InvalidArgument("marker '" + marker_names_[m] + "' is on an unknown segment");
  }
}

int MarkerSet::marker_index(const std::string& marker) const {
  for (size_t i = 0; i < marker_names_.size(); ++i)
    if (marker_names_[i] == marker) return static_cast<int>(i);
  return -1;
}

std::vector<std::vector<int>> MarkerSet::markers_by_segment() const {
  std::vector<std::vector<int>> out(segment_names_.size());
  for (size_t m = 0; m < marker_segments_.size(); ++m) out[marker_segments_[m]].push_back(static_cast<int>(m));
  return out;
}

}  // namespace mocaplabel
