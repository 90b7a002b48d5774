#include "mocaplabel/core/corrections.hpp"

#include <string>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {
namespace {

std::string describe(size_t i, const Correction& c) {
  return "correction " + std::to_string(i) + " (frame " + std::to_string(c.frame) + ", column " +
         std::to_string(c.column) + ")";
}

// The slot that carries a correction on into frame t (-1 where it ends):
// without fragment ids, the same slot while it holds a point; with them, the
// slot holding the fragment `id` in frame t (a point of no fragment is
// corrected in its own frame only).
Index next_slot(const PointFrames& take, const std::int32_t* fragments, std::int32_t id, Index t, Index slot) {
  if (!fragments) return take.present(t, slot) ? slot : -1;
  if (id < 0) return -1;
  const std::int32_t* row = fragments + t * take.points;
  if (row[slot] == id && take.present(t, slot)) return slot;
  for (Index s = 0; s < take.points; ++s)
    if (row[s] == id && take.present(t, s)) return s;
  return -1;
}

}  // namespace

ForcedLabels::ForcedLabels(const PointFrames& take, const std::int32_t* fragments,
                           const std::vector<Correction>& corrections, int markers) {
  if (corrections.empty()) return;
  cells_.assign(static_cast<size_t>(take.frames * take.points), kFree);
  for (size_t i = 0; i < corrections.size(); ++i) {
    const Correction& c = corrections[i];
    if (c.frame < 0 || c.frame >= take.frames)
      throw InvalidArgument(describe(i, c) + ": the take has frames 0 to " + std::to_string(take.frames - 1));
    if (c.column < 0 || c.column >= take.points)
      throw InvalidArgument(describe(i, c) + ": the take has columns 0 to " + std::to_string(take.points - 1));
    if (c.marker < -1 || c.marker >= markers)
      throw InvalidArgument(describe(i, c) + ": marker " + std::to_string(c.marker) + " is not one of the " +
                            std::to_string(markers) + " markers");
    if (!take.present(c.frame, c.column)) throw InvalidArgument(describe(i, c) + ": no point there");
    const std::int32_t id = fragments ? fragments[take.cell(c.frame, c.column)] : -1;
    Index slot = c.column;
    for (Index t = c.frame; t < take.frames; ++t) {
      if (t > c.frame) slot = next_slot(take, fragments, id, t, slot);
      if (slot < 0) break;
      if (c.marker >= 0)
        for (Index s = 0; s < take.points; ++s)
          if (cells_[static_cast<size_t>(take.cell(t, s))] == c.marker)
            cells_[static_cast<size_t>(take.cell(t, s))] = kFree;
      cells_[static_cast<size_t>(take.cell(t, slot))] = c.marker;
    }
  }
}

void impose_forced(const std::int32_t* forced, Index frames, Index points, std::int32_t* labels, float* confidence) {
  if (!forced) return;
  for (Index f = 0; f < frames; ++f) {
    const Index row = f * points;
    for (Index s = 0; s < points; ++s) {
      const std::int32_t want = forced[row + s];
      if (want == ForcedLabels::kFree) continue;
      if (want >= 0)
        for (Index o = 0; o < points; ++o)
          if (o != s && labels[row + o] == want) labels[row + o] = -1, confidence[row + o] = 0.0f;
      labels[row + s] = want;
      confidence[row + s] = want >= 0 ? 1.0f : 0.0f;
    }
  }
}

}  // namespace mocaplabel
