#include "robust/fragment_overlap.hpp"

#include <algorithm>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace mocaplabel::robust {
namespace {

// Summed confidence of each label a fragment carries.
struct Claims {
  std::vector<std::pair<std::int32_t, double>> support;

  double of(std::int32_t label) const {
    for (const auto& [l, s] : support)
      if (l == label) return s;
    return 0.0;
  }
  // Whether `label` is the fragment's best-supported label.
  bool main(std::int32_t label) const {
    double best = -1.0;
    std::int32_t which = -1;
    for (const auto& [l, s] : support)
      if (s > best) best = s, which = l;
    return which == label;
  }
  void add(std::int32_t label, double conf) {
    for (auto& [l, s] : support)
      if (l == label) {
        s += conf;
        return;
      }
    support.push_back({label, conf});
  }
};

}  // namespace

int drop_coexisting_claims(const PointFrames& take, const std::int32_t* fragments, std::int32_t* labels,
                           float* confidence) {
  const Index cells = take.frames * take.points;
  std::int32_t max_id = -1;
  for (Index c = 0; c < cells; ++c) max_id = std::max(max_id, fragments[c]);
  if (max_id < 0) return 0;
  // Dense index per fragment id: a flat table when ids fit in one int per
  // cell (column numbers, make_raw's 0..n-1), a hash map otherwise.
  const bool flat = static_cast<Index>(max_id) <= cells;
  std::vector<std::int32_t> table(flat ? static_cast<size_t>(max_id) + 1 : 0, -1);
  std::unordered_map<std::int32_t, std::int32_t> index;
  std::vector<Claims> claims;
  auto dense = [&](std::int32_t id) -> std::int32_t {
    std::int32_t& k = flat ? table[static_cast<size_t>(id)] : index.emplace(id, -1).first->second;
    if (k < 0) {
      k = static_cast<std::int32_t>(claims.size());
      claims.emplace_back();
    }
    return k;
  };
  for (Index c = 0; c < cells; ++c) {
    if (fragments[c] < 0) continue;
    Claims& cl = claims[static_cast<size_t>(dense(fragments[c]))];
    if (labels[c] >= 0) cl.add(labels[c], confidence[c]);
  }

  // Per frame: (label, fragment) for every present point whose fragment
  // claims the label and that is not labeled otherwise here; two fragments
  // under one label in one frame are a conflict.
  std::vector<std::pair<std::int32_t, std::int32_t>> here;
  std::vector<std::tuple<std::int32_t, std::int32_t, std::int32_t>> conflicts;  // (label, fragment, fragment)
  for (Index f = 0; f < take.frames; ++f) {
    here.clear();
    for (Index s = 0; s < take.points; ++s) {
      const Index c = take.cell(f, s);
      if (fragments[c] < 0 || !take.present(f, s)) continue;
      const std::int32_t g = dense(fragments[c]);
      for (const auto& [l, sup] : claims[static_cast<size_t>(g)].support)
        if (labels[c] < 0 || labels[c] == l) here.push_back({l, g});
    }
    if (here.size() < 2) continue;
    std::sort(here.begin(), here.end());
    for (size_t i = 0; i + 1 < here.size(); ++i)
      for (size_t j = i + 1; j < here.size() && here[j].first == here[i].first; ++j)
        if (here[j].second != here[i].second) conflicts.emplace_back(here[i].first, here[i].second, here[j].second);
  }
  if (conflicts.empty()) return 0;
  std::sort(conflicts.begin(), conflicts.end());
  conflicts.erase(std::unique(conflicts.begin(), conflicts.end()), conflicts.end());

  // The weaker claim of each conflict is dropped: a fragment's main label
  // beats another's minority label (part of a swap, or an exchange for a
  // while), else the summed confidence decides. Per label the claims are
  // taken strongest first, and a claim is dropped only by one that is kept:
  // a fragment that loses the label to a stronger one (an elbow's own
  // trajectory) does not take it off a third (the elbow's next trajectory,
  // which it also met).
  std::vector<std::pair<std::int32_t, std::int32_t>> lost;  // (fragment, label)
  auto stronger = [&](std::int32_t l, std::int32_t a, std::int32_t b) {
    const Claims& ca = claims[static_cast<size_t>(a)];
    const Claims& cb = claims[static_cast<size_t>(b)];
    const bool main_a = ca.main(l), main_b = cb.main(l);
    return main_a != main_b ? main_a : ca.of(l) > cb.of(l);
  };
  std::vector<std::int32_t> order, kept;  // one label's claimants; those keeping it
  for (size_t i = 0; i < conflicts.size();) {
    const std::int32_t l = std::get<0>(conflicts[i]);
    size_t end = i;
    order.clear();
    for (; end < conflicts.size() && std::get<0>(conflicts[end]) == l; ++end)
      order.push_back(std::get<1>(conflicts[end])), order.push_back(std::get<2>(conflicts[end]));
    std::sort(order.begin(), order.end());
    order.erase(std::unique(order.begin(), order.end()), order.end());
    std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return stronger(l, a, b); });
    kept.clear();
    for (std::int32_t g : order) {
      // Beaten when it meets a fragment that keeps the label.
      auto meets_kept = [&](const auto& c) {
        const std::int32_t other = std::get<1>(c) == g ? std::get<2>(c) : std::get<2>(c) == g ? std::get<1>(c) : -1;
        return other >= 0 && std::find(kept.begin(), kept.end(), other) != kept.end();
      };
      const bool beaten =
          std::any_of(conflicts.begin() + static_cast<long>(i), conflicts.begin() + static_cast<long>(end), meets_kept);
      if (beaten) lost.push_back({g, l});
      else kept.push_back(g);
    }
    i = end;
  }
  std::sort(lost.begin(), lost.end());
  for (Index c = 0; c < cells; ++c) {
    if (fragments[c] < 0 || labels[c] < 0) continue;
    const std::pair<std::int32_t, std::int32_t> key{dense(fragments[c]), labels[c]};
    if (std::binary_search(lost.begin(), lost.end(), key)) labels[c] = -1, confidence[c] = 0.0f;
  }
  return static_cast<int>(lost.size());
}

}  // namespace mocaplabel::robust
