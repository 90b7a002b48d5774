#include "mocaplabel/robust/fragment_vote.hpp"

#include <algorithm>
#include <unordered_map>
#include <vector>

namespace mocaplabel::robust {
namespace {

// A label holding at least this share of the winner's support in a fragment
// is a swap, not noise.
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
                    float* confidence) {
  std::unordered_map<std::int32_t, size_t> index;
  std::vector<Tally> tallies;
  const Index cells = frames * points;
  for (Index c = 0; c < cells; ++c) {
    const std::int32_t f = fragments[c];
    if (f < 0) continue;
    auto [it, fresh] = index.emplace(f, tallies.size());
    if (fresh) tallies.emplace_back();
    Tally& t = tallies[it->second];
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
      const Tally& t = tallies[index.at(frag[s])];
      if (t.winner < 0) continue;
      const float vote = static_cast<float>(std::min(1.0, t.winner_support / static_cast<double>(t.length)));
      if (lab[s] == t.winner) {
        con[s] = std::max(con[s], vote);
        continue;
      }
      if (lab[s] >= 0 && t.of(lab[s]) >= kSwapShare * t.winner_support) continue;
      const Index holder = slot_of[static_cast<size_t>(t.winner)];
      if (holder >= 0) {
        // Another point has the label: it keeps it if its own fragment agrees.
        const std::int32_t hf = frag[holder];
        if (hf < 0 || tallies[index.at(hf)].winner == t.winner) continue;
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
