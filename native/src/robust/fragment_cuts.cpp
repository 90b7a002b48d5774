#include "robust/fragment_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace mocaplabel::robust {
namespace {

// Two fragments swapped when continuing each other explains their points at
// least this much better than continuing themselves (squared prediction
// errors summed over both). A ratio, so it holds at any size, rate or noise:
// co-moving markers share their prediction errors and never pass it; two
// markers crossing closer than the noise cannot be told apart either way.
constexpr double kSwapRatio = 0.25;

// A fragment's last two samples before the frame being cut.
struct History {
  Index frame1 = -1, slot1 = -1;  // last seen
  std::int32_t piece1 = -1;
  Index frame2 = -1, slot2 = -1;  // seen before that
  std::int32_t piece2 = -1;
  std::int32_t piece = -1;  // its current piece, -1 = not seen yet
};

struct Track {
  size_t fragment;  // compact fragment index
  Eigen::Vector3d x, pred;  // point now; where its last frames say it would be
};

// Fragment ids as indices 0..n-1 into a table: the ids themselves when they
// are small (0..n-1 from make_raw, column numbers in files), else renumbered.
std::vector<std::int32_t> compact_ids(const std::int32_t* fragments, Index cells, size_t& count) {
  std::int32_t max_id = -1;
  for (Index c = 0; c < cells; ++c) max_id = std::max(max_id, fragments[c]);
  std::vector<std::int32_t> out(fragments, fragments + cells);
  if (static_cast<Index>(max_id) <= cells) {
    count = static_cast<size_t>(max_id + 1);
    return out;
  }
  std::unordered_map<std::int32_t, std::int32_t> index;
  for (auto& id : out)
    if (id >= 0) id = index.emplace(id, static_cast<std::int32_t>(index.size())).first->second;
  count = index.size();
  return out;
}

}  // namespace

std::vector<std::int32_t> cut_swapped_fragments(const PointFrames& take, const std::int32_t* fragments) {
  const Index cells = take.frames * take.points;
  size_t count = 0;
  std::vector<std::int32_t> out = compact_ids(fragments, cells, count);
  std::vector<History> hist(count);
  std::int32_t pieces = 0;
  std::vector<Track> tracks;
  std::vector<std::pair<double, size_t>> by_x;  // (x of the point now, track)
  std::vector<char> cut;
  for (Index t = 0; t < take.frames; ++t) {
    std::int32_t* row = out.data() + t * take.points;
    // Fragments tracked into this frame, with a constant-velocity prediction
    // where the same piece was also seen the frame before.
    tracks.clear();
    for (Index s = 0; s < take.points; ++s) {
      if (row[s] < 0) continue;
      if (!take.present(t, s)) {
        row[s] = -1;
        continue;
      }
      const History& h = hist[static_cast<size_t>(row[s])];
      // Seen the frame before (frame1 is -1, which is t - 1 at frame 0, until it was seen at all).
      if (h.frame1 < 0 || h.frame1 != t - 1) continue;
      const Eigen::Vector3d x1 = take.at(t - 1, h.slot1);
      const bool moving = h.frame2 >= 0 && h.frame2 == t - 2 && h.piece2 == h.piece1;
      tracks.push_back({static_cast<size_t>(row[s]), take.at(t, s),
                        moving ? Eigen::Vector3d(2.0 * x1 - take.at(t - 2, h.slot2)) : x1});
    }
    cut.assign(tracks.size(), 0);
    // By x, so each trajectory looks only at points near where it was heading.
    by_x.clear();
    for (size_t k = 0; k < tracks.size(); ++k) by_x.push_back({tracks[k].x.x(), k});
    std::sort(by_x.begin(), by_x.end());
    for (size_t a = 0; a < tracks.size(); ++a) {
      const Track& ta = tracks[a];
      const double keep_a = (ta.x - ta.pred).squaredNorm();
      // Of a swapped pair, the one that strayed further from its prediction
      // (keep_a >= keep_b) has the other's point within swapped < ratio *
      // 2 keep_a of its own: only that near is another trajectory's point
      // worth trying.
      const double reach2 = 2.0 * kSwapRatio * keep_a, reach = std::sqrt(reach2);
      size_t b = a;
      double best = reach2;
      for (auto it = std::lower_bound(by_x.begin(), by_x.end(), std::make_pair(ta.pred.x() - reach, size_t{0}));
           it != by_x.end() && it->first <= ta.pred.x() + reach; ++it) {
        const double d = (tracks[it->second].x - ta.pred).squaredNorm();
        if (it->second != a && d < best) best = d, b = it->second;
      }
      if (b == a) continue;
      const Track& tb = tracks[b];
      const double kept = keep_a + (tb.x - tb.pred).squaredNorm();
      const double swapped = best + (ta.x - tb.pred).squaredNorm();
      if (swapped < kSwapRatio * kept) cut[a] = cut[b] = 1;
    }
    for (size_t k = 0; k < tracks.size(); ++k)
      if (cut[k]) hist[tracks[k].fragment].piece = pieces++;
    for (Index s = 0; s < take.points; ++s) {
      if (row[s] < 0) continue;
      History& h = hist[static_cast<size_t>(row[s])];
      if (h.piece < 0) h.piece = pieces++;
      if (h.frame1 != t) {  // (an id twice in one frame keeps its first sample's history)
        h.frame2 = h.frame1, h.slot2 = h.slot1, h.piece2 = h.piece1;
        h.frame1 = t, h.slot1 = s, h.piece1 = h.piece;
      }
      row[s] = h.piece;
    }
  }
  return out;
}

}  // namespace mocaplabel::robust
