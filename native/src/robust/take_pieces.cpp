#include "robust/take_pieces.hpp"

#include <algorithm>

namespace mocaplabel::robust {

std::vector<char> lost_frames(const PointFrames& take, int markers, double share) {
  std::vector<Index> count(static_cast<size_t>(take.frames), 0);
  for (Index f = 0; f < take.frames; ++f)
    for (Index s = 0; s < take.points; ++s) count[static_cast<size_t>(f)] += take.present(f, s) ? 1 : 0;
  std::vector<Index> sorted(count);
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  if (!sorted.empty()) std::nth_element(sorted.begin(), mid, sorted.end());
  const Index usual = sorted.empty() ? 0 : std::min<Index>(*mid, markers);
  const double bar = share * static_cast<double>(usual);
  std::vector<char> lost(count.size(), 0);
  for (size_t f = 0; f < count.size(); ++f) lost[f] = static_cast<double>(count[f]) < bar ? 1 : 0;
  return lost;
}

std::vector<FrameRange> split_at_losses(const std::vector<char>& lost, Index min_run) {
  const Index frames = static_cast<Index>(lost.size());
  auto is_lost = [&](Index f) { return lost[static_cast<size_t>(f)] != 0; };
  std::vector<FrameRange> pieces;
  Index begin = 0;
  bool seen_before = false;  // a seen frame since the piece began
  for (Index f = 0; f < frames;) {
    if (!is_lost(f)) {
      seen_before = true;
      ++f;
      continue;
    }
    Index run_end = f;
    while (run_end < frames && is_lost(run_end)) ++run_end;
    if (seen_before && run_end < frames && run_end - f >= min_run) {
      const Index cut = f + (run_end - f) / 2;
      pieces.push_back({begin, cut});
      begin = cut;
      seen_before = false;
    }
    f = run_end;
  }
  pieces.push_back({begin, frames});
  return pieces;
}

FrameRange seen_span(const std::vector<char>& lost, FrameRange range) {
  FrameRange seen{-1, -1};
  for (Index f = range.begin; f < range.end; ++f) {
    if (lost[static_cast<size_t>(f)]) continue;
    if (seen.begin < 0) seen.begin = f;
    seen.end = f + 1;
  }
  return seen;
}

}  // namespace mocaplabel::robust
