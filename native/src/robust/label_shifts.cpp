#include "robust/label_shifts.hpp"

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace mocaplabel::robust {
namespace {

// As the pair check's sums (chain_check.cpp): at least 10 frames (ghosts
// last a few), the segment's own distances in tolerances squared, the mean
// per distance at least a quarter as labeled and a tenth of that after.
constexpr Index kMinFrames = 10;
constexpr double kRatio = 0.1;
constexpr double kBroken = 0.25;
// Rounds: a shift applied can free the point another shift needs.
constexpr int kRounds = 3;

// A shift: label y1 moves to the free point of fragment q; if y2 >= 0, the
// label y2 moves to the point y1 held; if x >= 0, the unlabeled marker x
// takes the point freed last. Fragments identify the points over frames.
struct Shift {
  std::int32_t set, q, y1, f1, y2, f2, x;
  bool operator<(const Shift& o) const {
    return std::tie(set, q, y1, f1, y2, f2, x) < std::tie(o.set, o.q, o.y1, o.f1, o.y2, o.f2, o.x);
  }
  bool operator==(const Shift& o) const {
    return std::tie(set, q, y1, f1, y2, f2, x) == std::tie(o.set, o.q, o.y1, o.f1, o.y2, o.f2, o.x);
  }
};

struct ShiftHash {
  size_t operator()(const Shift& s) const {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the fields
    for (std::int32_t v : {s.set, s.q, s.y1, s.f1, s.y2, s.f2, s.x}) {
      h ^= static_cast<std::uint32_t>(v);
      h *= 1099511628211ull;
    }
    return static_cast<size_t>(h);
  }
};

struct Evidence {
  double now = 0.0, after = 0.0;  // summed squared errors
  double now_pairs = 0.0, after_pairs = 0.0;
  // The moved markers' distances across their joints (loose tolerance), as
  // labeled and after: a triangle fits its mirror image as well, the
  // limbs beside it do not.
  double joint_now = 0.0, joint_after = 0.0, joints_after = 0.0;
  Index frames = 0;  // frames judged (the shift is applied wherever its fragments are)
};

// Squared, tolerance-scaled errors over the set's own pairs with both
// markers placed (place[i] = slot, -1 = none); returns the count of pairs.
double set_errors(const FitSet& set, const PointFrames& take, Index f, const std::vector<Index>& place,
                  double tolerance, double slack, double* pairs) {
  double e = 0.0;
  for (int i = 0; i < set.own; ++i)
    for (int j = i + 1; j < set.own; ++j) {
      const Index a = place[static_cast<size_t>(i)], b = place[static_cast<size_t>(j)];
      if (a < 0 || b < 0) continue;
      const double length = set.lengths(i, j);
      const double q =
          ((take.at(f, a) - take.at(f, b)).norm() - length) / distance_tolerance(length, false, tolerance, slack);
      e += q * q;
      *pairs += 1.0;
    }
  return e;
}

// Applies an accepted shift to its fragments in every frame: f1 is y2's (or
// unlabeled), f2 not y2's (x's, or unlabeled), q is y1's, each where that
// label is not held by another point of the frame; labels move with their
// confidence. slot_of: scratch (markers). Returns whether any label changed.
bool apply_shift(const Shift& s, const PointFrames& take, const std::int32_t* fragments, int n_markers,
                 std::vector<Index>& slot_of, std::int32_t* labels, float* confidence) {
  bool changed = false;
  auto frag = [&](Index f, Index t) { return fragments[take.cell(f, t)]; };
  for (Index f = 0; f < take.frames; ++f) {
    Index q = -1, p1 = -1, p2 = -1;
    std::fill(slot_of.begin(), slot_of.end(), Index{-1});
    for (Index t = 0; t < take.points; ++t) {
      const std::int32_t l = labels[take.cell(f, t)], g = frag(f, t);
      if (l >= 0 && l < n_markers) slot_of[static_cast<size_t>(l)] = t;
      if (g == s.q && (l < 0 || l >= n_markers) && take.present(f, t)) q = t;
      if (g == s.f1 && l == s.y1) p1 = t;
      if (s.y2 >= 0 && g == s.f2 && l == s.y2) p2 = t;
    }
    if (p1 < 0 && p2 < 0 && q < 0) continue;
    auto cell = [&](Index t) { return static_cast<size_t>(take.cell(f, t)); };
    auto free_for = [&](std::int32_t m, Index except) {
      const Index held = slot_of[static_cast<size_t>(m)];
      return held < 0 || held == except;
    };
    const float k1 = p1 >= 0 ? confidence[cell(p1)] : 0.0f, k2 = p2 >= 0 ? confidence[cell(p2)] : 0.0f;
    auto set = [&](Index t, std::int32_t m, float k) {
      labels[cell(t)] = m;
      confidence[cell(t)] = m < 0 ? 0.0f : k;
      changed = true;
    };
    // The labels leave first, then take their new points.
    if (p2 >= 0) set(p2, -1, 0.0f);
    if (p1 >= 0) set(p1, -1, 0.0f);
    if (p1 >= 0) slot_of[static_cast<size_t>(s.y1)] = -1;
    if (p2 >= 0) slot_of[static_cast<size_t>(s.y2)] = -1;
    if (p1 >= 0 && s.y2 >= 0 && free_for(s.y2, p1)) set(p1, s.y2, p2 >= 0 ? k2 : k1);
    const Index freed = s.y2 >= 0 ? p2 : p1;
    if (freed >= 0 && s.x >= 0 && free_for(s.x, freed)) set(freed, s.x, std::min(k1, p2 >= 0 ? k2 : k1));
    if (q >= 0 && free_for(s.y1, q)) set(q, s.y1, p1 >= 0 ? k1 : 0.5f);
  }
  return changed;
}

int one_round(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments, std::int32_t* labels,
              float* confidence, double tolerance, double slack) {
  const auto& sets = body.fit_sets();
  const int n_markers = body.marker_count();
  // Unordered: every judged frame adds to it, and a tree's lookups were much of this stage's time.
  std::unordered_map<Shift, Evidence, ShiftHash> evidence;
  std::vector<Index> slot_of(static_cast<size_t>(n_markers)), free_slots, place, moved;
  auto frag = [&](Index f, Index s) { return fragments[take.cell(f, s)]; };
  // Squared errors of marker m at slot s to its labeled neighbours across
  // a joint (tolerance tripled over the length, as in the tracker's gate);
  // `count`: how many were judged.
  const auto& neighbours = body.neighbours();
  auto joint_errors = [&](Index f, int m, Index s, double* count) {
    double e = 0.0;
    for (const auto& n : neighbours[static_cast<size_t>(m)]) {
      const Index t = slot_of[static_cast<size_t>(n.marker)];
      if (!n.across_joint || t < 0) continue;
      const double q =
          ((take.at(f, s) - take.at(f, t)).norm() - n.length) / distance_tolerance(n.length, true, tolerance, slack);
      e += q * q;
      if (count) *count += 1.0;
    }
    return e;
  };
  for (Index f = 0; f < take.frames; ++f) {
    std::fill(slot_of.begin(), slot_of.end(), Index{-1});
    free_slots.clear();
    for (Index s = 0; s < take.points; ++s) {
      const std::int32_t m = labels[take.cell(f, s)];
      if (m >= 0 && m < n_markers) slot_of[static_cast<size_t>(m)] = s;
      else if (take.present(f, s) && frag(f, s) >= 0) free_slots.push_back(s);
    }
    if (free_slots.empty()) continue;
    for (size_t si = 0; si < sets.size(); ++si) {
      const FitSet& set = sets[si];
      if (set.own < 2) continue;
      place.assign(static_cast<size_t>(set.own), -1);
      int labeled = 0;
      for (int i = 0; i < set.own; ++i) {
        place[static_cast<size_t>(i)] = slot_of[static_cast<size_t>(set.markers[static_cast<size_t>(i)])];
        labeled += place[static_cast<size_t>(i)] >= 0 ? 1 : 0;
      }
      if (labeled < 2) continue;
      double now_pairs = 0.0;
      const double now = set_errors(set, take, f, place, tolerance, slack, &now_pairs);
      // Labels that keep their distances are not shifted (and most frames end here).
      if (now < kBroken * now_pairs) continue;
      // The segment's reach: its largest own distance, from any of its labeled points.
      double reach = 0.0;
      for (int i = 0; i < set.own; ++i)
        for (int j = i + 1; j < set.own; ++j) reach = std::max(reach, set.lengths(i, j));
      reach += 2.0 * tolerance;
      for (const Index q : free_slots) {
        bool near = false;
        for (const Index p : place) near = near || (p >= 0 && (take.at(f, q) - take.at(f, p)).norm() <= reach);
        if (!near) continue;
        auto consider = [&](int i1, int i2, int ix) {
          moved = place;
          Index freed = moved[static_cast<size_t>(i1)];
          moved[static_cast<size_t>(i1)] = q;
          if (i2 >= 0) {
            const Index held = moved[static_cast<size_t>(i2)];
            moved[static_cast<size_t>(i2)] = freed;
            freed = held;
          }
          if (ix >= 0) moved[static_cast<size_t>(ix)] = freed;
          double after_pairs = 0.0;
          const double after = set_errors(set, take, f, moved, tolerance, slack, &after_pairs);
          if (after_pairs < now_pairs) return;  // fewer distances judged: not comparable
          const auto y = [&](int i) { return i < 0 ? -1 : set.markers[static_cast<size_t>(i)]; };
          const Shift key{static_cast<std::int32_t>(si),
                          frag(f, q),
                          y(i1),
                          frag(f, place[static_cast<size_t>(i1)]),
                          y(i2),
                          i2 < 0 ? -1 : frag(f, place[static_cast<size_t>(i2)]),
                          y(ix)};
          Evidence& ev = evidence[key];
          for (int i : {i1, i2, ix}) {
            if (i < 0) continue;
            const int m = set.markers[static_cast<size_t>(i)];
            if (i != ix) ev.joint_now += joint_errors(f, m, place[static_cast<size_t>(i)], nullptr);
            ev.joint_after += joint_errors(f, m, moved[static_cast<size_t>(i)], &ev.joints_after);
          }
          ev.now += now;
          ev.now_pairs += now_pairs;
          ev.after += after;
          ev.after_pairs += after_pairs;
          ++ev.frames;
        };
        for (int i1 = 0; i1 < set.own; ++i1) {
          if (place[static_cast<size_t>(i1)] < 0) continue;
          for (int i2 = -1; i2 < set.own; ++i2) {
            if (i2 == i1 || (i2 >= 0 && place[static_cast<size_t>(i2)] < 0)) continue;
            for (int ix = -1; ix < set.own; ++ix)
              if (ix < 0 || place[static_cast<size_t>(ix)] < 0) consider(i1, i2, ix);
          }
        }
      }
    }
  }
  struct Candidate {
    Shift shift;
    const Evidence* ev;
    double fit;  // mean squared error per distance after the shift
  };
  std::vector<Candidate> candidates;
  for (const auto& [shift, ev] : evidence) {
    if (ev.frames < kMinFrames || ev.now_pairs == 0.0 || ev.after_pairs == 0.0) continue;
    const double now = ev.now / ev.now_pairs, after = ev.after / ev.after_pairs;
    if (now < kBroken || after >= kRatio * now) continue;
    // Across the joints no worse, or within half the (loose) tolerance.
    if (ev.joint_after > std::max(ev.joint_now, kBroken * ev.joints_after)) continue;
    candidates.push_back({shift, &ev, after});
  }
  // In the shifts' order, then the best fitting first (not the largest gain:
  // where the whole segment is shifted, a wrong shift can gain as much from
  // labels that fit badly).
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.shift < b.shift; });
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.fit < b.fit; });
  // A fragment is one marker, so an accepted shift relabels its fragments
  // wherever they are (apply_shift), not only in the frames it was judged
  // on, which skip those where the segment happened to fit.
  int applied = 0;
  // A shift sharing a fragment with one applied before waits for the next
  // round: it was judged on the labels that shift changed.
  std::vector<std::int32_t> used_fragments;
  auto used = [](const std::vector<std::int32_t>& v, std::int32_t x) {
    return x >= 0 && std::find(v.begin(), v.end(), x) != v.end();
  };
  for (const Candidate& c : candidates) {
    const Shift& s = c.shift;
    if (used(used_fragments, s.q) || used(used_fragments, s.f1) || used(used_fragments, s.f2)) continue;
    // The same shift without the unlabeled marker, where it passes too:
    // the one that labels more of the segment goes.
    if (s.x < 0 && std::any_of(
                       candidates.begin(), candidates.end(),
                       [&](const Candidate& o) {
                         return o.shift.x >= 0 && o.shift.set == s.set && o.shift.q == s.q && o.shift.y1 == s.y1 &&
                                o.shift.f1 == s.f1 && o.shift.y2 == s.y2 && o.shift.f2 == s.f2;
                       }))
      continue;
    for (const std::int32_t g : {s.q, s.f1, s.f2}) used_fragments.push_back(g);
    applied += apply_shift(s, take, fragments, n_markers, slot_of, labels, confidence) ? 1 : 0;
  }
  return applied;
}

}  // namespace

int undo_label_shifts(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                      std::int32_t* labels, float* confidence, double tolerance, double slack) {
  if (!fragments || take.frames == 0) return 0;
  int applied = 0;
  for (int round = 0; round < kRounds; ++round) {
    const int n = one_round(body, take, fragments, labels, confidence, tolerance, slack);
    if (n == 0) break;
    applied += n;
  }
  return applied;
}

}  // namespace mocaplabel::robust
