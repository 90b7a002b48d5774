#include "robust/sweep_merge.hpp"

#include <algorithm>
#include <vector>

namespace mocaplabel::robust {

void merge_sweeps(Index frames, Index points, int markers, std::int32_t* labels, float* confidence,
                  const std::int32_t* other_labels, const float* other_confidence) {
  struct Candidate {
    float conf;
    Index slot;
    std::int32_t label;
  };
  std::vector<Candidate> cands;
  std::vector<char> marker_taken(static_cast<size_t>(markers));
  std::vector<char> slot_taken(static_cast<size_t>(points));
  for (Index f = 0; f < frames; ++f) {
    std::int32_t* lab = labels + f * points;
    float* con = confidence + f * points;
    const std::int32_t* lab2 = other_labels + f * points;
    const float* con2 = other_confidence + f * points;
    cands.clear();
    bool differ = false;
    for (Index s = 0; s < points; ++s) {
      const std::int32_t a = lab[s], b = lab2[s];
      if (a != b) differ = true;
      if (a >= 0 && a == b) {
        cands.push_back({1.0f - (1.0f - con[s]) * (1.0f - con2[s]), s, a});
      } else {
        // Two sweeps naming different markers: neither is sure. One sweep
        // without a label is no evidence against the other (it may have lost
        // the marker for a while).
        const float doubt = (a >= 0 && b >= 0) ? 0.5f : 1.0f;
        if (a >= 0) cands.push_back({doubt * con[s], s, a});
        if (b >= 0) cands.push_back({doubt * con2[s], s, b});
      }
    }
    if (!differ) {
      for (Index s = 0; s < points; ++s)
        if (lab[s] >= 0) con[s] = 1.0f - (1.0f - con[s]) * (1.0f - con2[s]);
      continue;
    }
    std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) { return x.conf > y.conf; });
    std::fill(marker_taken.begin(), marker_taken.end(), 0);
    std::fill(slot_taken.begin(), slot_taken.end(), 0);
    for (Index s = 0; s < points; ++s) lab[s] = -1, con[s] = 0.0f;
    for (const auto& c : cands) {
      if (slot_taken[static_cast<size_t>(c.slot)] || marker_taken[static_cast<size_t>(c.label)]) continue;
      slot_taken[static_cast<size_t>(c.slot)] = 1;
      marker_taken[static_cast<size_t>(c.label)] = 1;
      lab[c.slot] = c.label;
      con[c.slot] = c.conf;
    }
  }
}

}  // namespace mocaplabel::robust
