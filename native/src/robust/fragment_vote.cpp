#include "robust/fragment_vote.hpp"

#include <algorithm>
#include <unordered_map>
#include <vector>

namespace mocaplabel::robust {
namespace {

// A label holding at least this share of the winner's support in a fragment
// is a swap, not noise (when the fragments may still hold swaps).
constexpr double kSwapShare = 0.25;

struct Tally {
  std::vector<std::pair<std::int32_t, double>> support;  // (label, summed confidence)
  Index length = 0;
  std::int32_t winner = -1;
  double winner_support = 0.0;

  double of(std::int32_t label) const {
    for (const auto& [l, s] : support)
      if (l == label) return s;
    return 0.0;
  }
};

}  // namespace

void vote_fragments(Index frames, Index points, int markers, const std::int32_t* fragments, std::int32_t* labels,
                    float* confidence, bool may_hold_swaps) {
  const Index cells = frames * points;
  // Ids are mostly small (0..n-1 from make_raw, column numbers in files): a
  // flat table from id to tally when they fit in one int per cell, a hash map otherwise.
  std::int32_t max_id = -1;
  for (Index c = 0; c < cells; ++c) max_id = std::max(max_id, fragments[c]);
  if (max_id < 0) return;
  const bool flat = static_cast<Index>(max_id) <= cells;
  std::vector<std::int32_t> table(flat ? static_cast<size_t>(max_id) + 1 : 0, -1);
  std::unordered_map<std::int32_t, std::int32_t> index;
  std::vector<Tally> tallies;
  auto tally_of = [&](std::int32_t id) -> size_t {
    std::int32_t& k = flat ? table[static_cast<size_t>(id)] : index.emplace(id, -1).first->second;
    if (k < 0) {
      k = static_cast<std::int32_t>(tallies.size());
      tallies.emplace_back();
    }
    return static_cast<size_t>(k);
  };
  for (Index c = 0; c < cells; ++c) {
    const std::int32_t f = fragments[c];
    if (f < 0) continue;
    Tally& t = tallies[tally_of(f)];
    ++t.length;
    if (labels[c] < 0) continue;
    auto s = std::find_if(t.support.begin(), t.support.end(), [&](const auto& e) { return e.first == labels[c]; });
    if (s == t.support.end()) t.support.push_back({labels[c], confidence[c]});
    else s->second += confidence[c];
  }
  if (tallies.empty()) return;
  for (auto& t : tallies)
    for (const auto& [l, s] : t.support)
      if (s > t.winner_support) t.winner_support = s, t.winner = l;

  std::vector<Index> slot_of(static_cast<size_t>(markers));
  for (Index fr = 0; fr < frames; ++fr) {
    std::int32_t* lab = labels + fr * points;
    float* con = confidence + fr * points;
    const std::int32_t* frag = fragments + fr * points;
    std::fill(slot_of.begin(), slot_of.end(), -1);
    for (Index s = 0; s < points; ++s)
      if (lab[s] >= 0) slot_of[static_cast<size_t>(lab[s])] = s;
    for (Index s = 0; s < points; ++s) {
      if (frag[s] < 0) continue;
      const Tally& t = tallies[tally_of(frag[s])];
      if (t.winner < 0) continue;
      const float vote = static_cast<float>(std::min(1.0, t.winner_support / static_cast<double>(t.length)));
      if (lab[s] == t.winner) {
        con[s] = std::max(con[s], vote);
        continue;
      }
      if (may_hold_swaps && lab[s] >= 0 && t.of(lab[s]) >= kSwapShare * t.winner_support) continue;
      const Index holder = slot_of[static_cast<size_t>(t.winner)];
      if (holder >= 0) {
        // Another point has the label: it keeps it if its own fragment agrees.
        const std::int32_t hf = frag[holder];
        if (hf < 0 || tallies[tally_of(hf)].winner == t.winner) continue;
        lab[holder] = -1;
        con[holder] = 0.0f;
      }
      if (lab[s] >= 0) slot_of[static_cast<size_t>(lab[s])] = -1;
      lab[s] = t.winner;
      con[s] = vote;
      slot_of[static_cast<size_t>(t.winner)] = s;
    }
  }
}

}  // namespace mocaplabel::robust
