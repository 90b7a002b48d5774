// Where each fragment (trajectory id) has been seen without a break during
// one sweep of the tracker: tells whether a point's fragment was
// already there, as another point, in the frame a hidden marker was last
// seen, so that point cannot be that marker.
#pragma once

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

class FragmentRuns {
 public:
  // fragments: (frames, points) ids or null; ids are mostly small (column
  // numbers, make_raw's 0..n-1): a flat table when they fit, a map otherwise.
  FragmentRuns(const std::int32_t* fragments, Index cells) {
    std::int32_t max_id = -1;
    if (fragments)
      for (Index c = 0; c < cells; ++c) max_id = std::max(max_id, fragments[c]);
    flat_ = max_id >= 0 && static_cast<Index>(max_id) <= cells;
    if (flat_) table_.resize(static_cast<size_t>(max_id) + 1);
  }

  // A new sweep (or direction) starts: nothing seen yet.
  void clear() {
    std::fill(table_.begin(), table_.end(), Run{});
    map_.clear();
  }

  // Fragment f is seen in frame t, the sweep going in direction dir.
  void see(std::int32_t f, Index t, int dir) {
    if (f < 0) return;
    Run& r = flat_ ? table_[static_cast<size_t>(f)] : map_[f];
    if (r.last != t - dir) r.start = t;
    r.last = t;
  }

  // While labeling frame t (before its see calls): whether fragment f, seen
  // in t, was seen without a break since frame `at` or earlier (at is behind t).
  bool seen_since(std::int32_t f, Index at, Index t, int dir) const {
    if (f < 0) return false;
    const Run* r = nullptr;
    if (flat_) {
      if (static_cast<size_t>(f) < table_.size()) r = &table_[static_cast<size_t>(f)];
    } else {
      const auto it = map_.find(f);
      if (it != map_.end()) r = &it->second;
    }
    return r && r->last == t - dir && dir * (at - r->start) >= 0;
  }

 private:
  struct Run {
    Index start = -1;
    Index last = -2;
  };
  bool flat_ = false;
  std::vector<Run> table_;
  std::unordered_map<std::int32_t, Run> map_;
};

}  // namespace mocaplabel::robust
