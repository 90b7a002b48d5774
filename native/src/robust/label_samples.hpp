// Helpers shared by the take-level exchange checks (private): a sample of
// the take's frames with each marker's slot, and an exchange of two labels
// over the whole take.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust::label_samples {

// Enough frames to outvote any stretch of odd poses, few enough that the
// checks stay cheap on hour-long takes.
constexpr Index kMaxSamples = 600;

inline void exchange_everywhere(Index cells, std::int32_t* labels, int a, int b) {
  for (Index c = 0; c < cells; ++c) {
    if (labels[c] == a) labels[c] = b;
    else if (labels[c] == b) labels[c] = a;
  }
}

// Relabels the whole take by a permutation of a few markers: every label
// from[i] becomes to[i] (a pair exchange is {a, b} -> {b, a}).
inline void relabel_everywhere(Index cells, std::int32_t* labels, const std::vector<int>& from,
                               const std::vector<int>& to) {
  for (Index c = 0; c < cells; ++c)
    for (size_t i = 0; i < from.size(); ++i)
      if (labels[c] == from[i]) {
        labels[c] = to[i];
        break;
      }
}

// Marker -> slot of every sampled frame (at most kMaxSamples spread over the
// take), built once per check instead of once per pair.
struct Samples {
  std::vector<Index> frames;
  std::vector<std::vector<Index>> slots;

  Samples(const PointFrames& take, const std::int32_t* labels, int n_markers) {
    const Index stride = std::max<Index>(1, take.frames / kMaxSamples);
    for (Index f = 0; f < take.frames; f += stride) {
      std::vector<Index> slot_of(static_cast<size_t>(n_markers), -1);
      for (Index s = 0; s < take.points; ++s) {
        const std::int32_t m = labels[take.cell(f, s)];
        if (m >= 0) slot_of[static_cast<size_t>(m)] = s;
      }
      frames.push_back(f);
      slots.push_back(std::move(slot_of));
    }
  }
  void exchange(int a, int b) {
    for (auto& row : slots) std::swap(row[static_cast<size_t>(a)], row[static_cast<size_t>(b)]);
  }
  // The slots after relabel_everywhere(from, to): marker to[i] now has the
  // slot marker from[i] had.
  void relabel(const std::vector<int>& from, const std::vector<int>& to) {
    for (auto& row : slots) {
      std::vector<Index> old;
      for (const int m : from) old.push_back(row[static_cast<size_t>(m)]);
      for (size_t i = 0; i < to.size(); ++i) row[static_cast<size_t>(to[i])] = old[i];
    }
  }
};

}  // namespace mocaplabel::robust::label_samples
