#include "robust/chain_check.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include "robust/tracker_constants.hpp"

namespace mocaplabel::robust {
namespace {

// Frames with evidence a stretch needs: fewer cannot outvote a pose where
// the wrist happens to sit at the upper arm's length from the shoulder.
// Short, because a raw tracker's trajectories in a gappy take can be a few
// frames long and each may carry the exchange (and its votes are nearly
// all or nothing).
constexpr Index kMinStretch = 4;
// A frame votes when the labels miss the distances by more than a rigid
// distance may (the length tolerance, not the joint's looser one) and the
// exchange keeps them four times better; most
// of the stretch's frames with a neighbour labeled must vote.
constexpr double kRatio = 0.25;
constexpr double kMajority = 0.6;
// A long stretch can also be judged by its sums: a pair whose exchange
// moves each distance by less than the tolerance (shank markers a few
// centimetres apart) never votes frame by frame, but over many frames
// the exchanged labels fit clearly better or not. The sums count the
// marker's own segment only, in tolerances squared: exchanged, they must
// fall to a tenth, from a mean of at least a quarter (right labels stay
// near the noise). A pair whose exchange fits only twice better (a
// template of another build) stays.
constexpr Index kMinSumStretch = 10;
constexpr double kSumRatio = 0.1;
constexpr double kSumBroken = 0.25;
// A frame whose labels miss their distances by a quarter of the tolerance
// or less (in the mean square) counts for the labels as they are.
constexpr double kQuiet = 0.0625;
// (The sums also count the distances across a joint that the take showed
// steady: tracker_detail::kSteadyJointSpread.)

// Markers whose labels a stretch may have moved round: the point labeled
// m[i] is really m[i + 1] (cyclically). Two markers: an exchange.
struct Group {
  std::vector<int> m;
  bool has(int marker) const { return std::find(m.begin(), m.end(), marker) != m.end(); }
  int next(size_t i) const { return m[(i + 1) % m.size()]; }
};

// Pairs of one-marker segments joined by a fit set: the child's set borrows
// the parent's only marker.
std::vector<Group> chain_pairs(const BodyModel& body) {
  const auto& sets = body.fit_sets();
  const auto& set_of = body.fit_set_of_marker();
  std::vector<Group> out;
  for (const auto& set : sets) {
    if (set.own != 1 || set.markers.size() != 2) continue;
    const int parent = set.markers[1];
    const int ps = set_of[static_cast<size_t>(parent)];
    if (ps < 0 || sets[static_cast<size_t>(ps)].own != 1) continue;
    out.push_back({{parent, set.markers[0]}});
  }
  return out;
}

// Every two of a segment's own markers. (With the borrowed marker too, an
// exchange across the joint with the parent's marker: the bench's rows the
// same over 13 draws, at a third more of the check's time.)
std::vector<Group> set_pairs(const BodyModel& body) {
  std::vector<Group> out;
  for (const auto& set : body.fit_sets())
    for (int i = 0; i < set.own; ++i)
      for (int j = i + 1; j < set.own; ++j)
        out.push_back({{set.markers[static_cast<size_t>(i)], set.markers[static_cast<size_t>(j)]}});
  return out;
}

// Both rotations of every three of a segment's own markers: three labels
// moved round (a foot's toe, tip and midfoot markers) fit worse after any
// exchange of two, so the pair check leaves them.
std::vector<Group> set_rotations(const BodyModel& body) {
  std::vector<Group> out;
  for (const auto& set : body.fit_sets())
    for (int i = 0; i < set.own; ++i)
      for (int j = i + 1; j < set.own; ++j)
        for (int k = j + 1; k < set.own; ++k) {
          const int a = set.markers[static_cast<size_t>(i)], b = set.markers[static_cast<size_t>(j)],
                    c = set.markers[static_cast<size_t>(k)];
          out.push_back({{a, b, c}});
          out.push_back({{a, c, b}});
        }
  return out;
}

int exchange_stretches(const std::vector<Group>& pairs, const BodyModel& body, const PointFrames& take,
                       const std::int32_t* fragments, std::int32_t* labels, double tolerance, double slack,
                       const BodyModel* measured = nullptr) {
  const double steady_spread = tracker_detail::kSteadyJointSpread * tolerance;
  if (pairs.empty()) return 0;
  const auto& neighbours = body.neighbours();
  auto tol = [&](const Neighbour& n) { return distance_tolerance(n, tolerance, slack); };
  const int n_markers = body.marker_count();
  std::vector<Index> slot_of(static_cast<size_t>(n_markers));
  auto fill_slots = [&](Index f) {
    std::fill(slot_of.begin(), slot_of.end(), Index{-1});
    for (Index s = 0; s < take.points; ++s) {
      const std::int32_t m = labels[take.cell(f, s)];
      if (m >= 0 && m < n_markers) slot_of[static_cast<size_t>(m)] = s;
    }
  };
  // Squared, tolerance-scaled distance errors of marker m placed at slot s,
  // to its labeled neighbours other than `skip`, with the floor (what errors
  // of one tolerance would add); `steady`: the same for the sums, to the
  // neighbours on the marker's own segment (the template's lengths at the
  // subject's size) and across a joint only where the take showed the
  // distance steady (kSteadyJointSpread, its measured length): distances across
  // a joint follow the pose, and summed over a stretch they would outweigh
  // the rigid ones (the measured lengths for every distance were tried:
  // more exchanged wrongly).
  struct Errors {
    double all = 0.0, floor = 0.0, steady = 0.0, steady_floor = 0.0;
    Errors& operator+=(const Errors& o) {
      all += o.all, floor += o.floor, steady += o.steady, steady_floor += o.steady_floor;
      return *this;
    }
    Errors operator-(const Errors& o) const {
      return {all - o.all, floor - o.floor, steady - o.steady, steady_floor - o.steady_floor};
    }
  };
  // only: every neighbour outside `skip` (null: none), or only those in it.
  // moved: the slots the labels of a rotated group sit at after the
  // rotation (group order), for the group's own distances; null: as labeled.
  auto add_errors = [&](Index f, int m, Index s, const Group* skip, Errors& e, bool only = false,
                        const Index* moved = nullptr) {
    const Eigen::Vector3d x = take.at(f, s);
    const auto& mlist = measured ? measured->neighbours()[static_cast<size_t>(m)] : neighbours[static_cast<size_t>(m)];
    size_t idx = 0;
    for (const auto& n : neighbours[static_cast<size_t>(m)]) {
      const Neighbour& mn = mlist[idx++];
      Index t = slot_of[static_cast<size_t>(n.marker)];
      if (moved)
        for (size_t i = 0; i < skip->m.size(); ++i)
          if (skip->m[i] == n.marker) t = moved[i];
      if (!moved && (skip && skip->has(n.marker)) != only) continue;
      if (t < 0) continue;
      const double off = (x - take.at(f, t)).norm() - n.length;
      const double q = off / tol(n), r = tolerance / tol(n);
      e.all += q * q;
      e.floor += r * r;
      if (n.across_joint) {
        // Across a joint, where the take showed the distance steady.
        if (!(measured && mn.spread > 0.0 && mn.spread < steady_spread)) continue;
        const double qj = (off + n.length - mn.length) / (tolerance + mn.spread);
        e.steady += qj * qj;
        e.steady_floor += 1.0;
        continue;
      }
      const double qs = off / distance_tolerance(n.length, false, tolerance, slack);
      e.steady += qs * qs;
      e.steady_floor += 1.0;
    }
  };
  // Per frame, each marker's errors at its own point to every labeled
  // neighbour, computed once (a marker is in several pairs): the pair's
  // "as labeled" errors are these less the terms of the pair's other markers.
  std::vector<Errors> own(static_cast<size_t>(n_markers));
  std::vector<Index> own_frame(static_cast<size_t>(n_markers), -1);
  auto own_errors = [&](Index f, int m, Index s) -> const Errors& {
    Errors& o = own[static_cast<size_t>(m)];
    if (own_frame[static_cast<size_t>(m)] != f) {
      o = Errors{};
      add_errors(f, m, s, nullptr, o);
      own_frame[static_cast<size_t>(m)] = f;
    }
    return o;
  };
  auto errors_as_labeled = [&](Index f, int m, Index s, const Group& group, Errors& e) {
    const Errors& o = own_errors(f, m, s);
    Errors term;
    add_errors(f, m, s, &group, term, true);
    e += o - term;
  };
  // Per pair: the first frame of the open stretch (-1: none), its votes and
  // its frames with evidence (a neighbour other than the pair's labeled).
  std::vector<Index> begin(pairs.size(), -1);
  std::vector<int> votes(pairs.size(), 0), seen(pairs.size(), 0);
  std::vector<double> sum_now(pairs.size(), 0.0), sum_swapped(pairs.size(), 0.0), sum_floor(pairs.size(), 0.0);
  // The fragments the group's labels were on in the frame before (-1: none).
  // Fixed arrays: this runs for every group in every frame.
  constexpr size_t kMaxGroup = 3;
  std::vector<std::array<std::int32_t, kMaxGroup>> frag_of(pairs.size());
  for (auto& f : frag_of) f.fill(-1);
  std::array<Index, kMaxGroup> slots{}, moved_slots{};
  std::array<std::int32_t, kMaxGroup> frags{};
  auto fragment = [&](Index f, Index s) { return fragments ? fragments[take.cell(f, s)] : std::int32_t{-1}; };
  int exchanged = 0;
  auto close = [&](size_t k, Index end) {
    const Group& p = pairs[k];
    const Index b0 = begin[k];
    const bool by_votes = seen[k] >= kMinStretch && votes[k] >= kMajority * seen[k];
    const bool by_sums =
        seen[k] >= kMinSumStretch && sum_swapped[k] < kSumRatio * sum_now[k] && sum_now[k] > kSumBroken * sum_floor[k];
    // Most of the take in one stretch (no gap broke it): the take-level
    // checks judge that, with what the template's distances can tell apart
    // (a template of another build fits a near-equilateral head rotated).
    const bool part = 2 * (end - b0) <= take.frames;
    if (b0 >= 0 && part && (by_votes || by_sums)) {
      for (Index f = b0; f < end; ++f)
        for (Index s = 0; s < take.points; ++s) {
          std::int32_t& l = labels[take.cell(f, s)];
          for (size_t i = 0; i < p.m.size(); ++i)
            if (l == p.m[i]) {
              l = p.next(i);
              break;
            }
        }
      ++exchanged;
    }
    begin[k] = -1;
    votes[k] = seen[k] = 0;
    sum_now[k] = sum_swapped[k] = sum_floor[k] = 0.0;
  };
  // A stretch is exchanged when it closes, in frames before the current one:
  // the current frame's slots stay right.
  for (Index f = 0; f < take.frames; ++f) {
    fill_slots(f);
    for (size_t k = 0; k < pairs.size(); ++k) {
      const Group& p = pairs[k];
      const size_t n = p.m.size();
      bool all_seen = true;
      for (size_t i = 0; i < n; ++i) {
        slots[i] = slot_of[static_cast<size_t>(p.m[i])];
        all_seen = all_seen && slots[i] >= 0;
      }
      if (!all_seen) {
        close(k, f);
        frag_of[k].fill(-1);
        continue;
      }
      // A label moved to another fragment starts a new stretch: the tracker
      // may have exchanged the two there while both were seen.
      if (fragments) {
        bool same = true;
        frags.fill(-1);
        for (size_t i = 0; i < n; ++i) {
          frags[i] = fragment(f, slots[i]);
          same = same && frags[i] >= 0 && frags[i] == frag_of[k][i];
        }
        if (!same) close(k, f);
        frag_of[k] = frags;
      }
      if (begin[k] < 0) begin[k] = f;
      Errors now, swapped;
      // Every marker of the group quiet at its point (to all its labeled
      // neighbours): the frame counts for the labels, with the errors as
      // cached (the group's own distances fit as well), not tried moved.
      bool quiet = true;
      for (size_t i = 0; i < n; ++i) {
        const Errors& o = own_errors(f, p.m[i], slots[i]);
        quiet = quiet && o.all < kQuiet * o.floor;
        now += o;
      }
      // An exchange keeps the pair's own distance: both sides leave it out.
      // A rotation does not: both sides count the group's distances, as
      // labeled (the cached errors) and as rotated.
      const bool rotation = n > 2;
      if (!quiet && !rotation) {
        now = Errors{};
        for (size_t i = 0; i < n; ++i) errors_as_labeled(f, p.m[i], slots[i], p, now);
      }
      if (now.floor < 1e-9) continue;  // no neighbour labeled (a difference, so not exactly 0)
      if (quiet || now.all < kQuiet * now.floor) {
        swapped =
            now;  // fits well as labeled: evidence for the labels (and the most frames: not worth the exchange's cost)
      } else {
        if (rotation) {
          // The point at slots[i] takes label next(i): label m[j] ends at slots[j - 1].
          for (size_t j = 0; j < n; ++j) moved_slots[j] = slots[(j + n - 1) % n];
          for (size_t i = 0; i < n; ++i) add_errors(f, p.next(i), slots[i], &p, swapped, false, moved_slots.data());
        } else {
          for (size_t i = 0; i < n; ++i) add_errors(f, p.next(i), slots[i], &p, swapped);
        }
      }
      ++seen[k];
      sum_now[k] += now.steady;
      sum_swapped[k] += swapped.steady;
      sum_floor[k] += now.steady_floor;
      if (now.all > now.floor && swapped.all < kRatio * now.all) ++votes[k];
    }
  }
  for (size_t k = 0; k < pairs.size(); ++k) close(k, take.frames);
  return exchanged;
}

}  // namespace

int exchange_chain_stretches(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                             std::int32_t* labels, double tolerance, double slack) {
  return exchange_stretches(chain_pairs(body), body, take, fragments, labels, tolerance, slack);
}

int exchange_set_stretches(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                           std::int32_t* labels, double tolerance, double slack, const BodyModel* measured) {
  // Rotations first: an exchange of two of three labels moved round fits
  // better than they are and leaves two exchanged, which a rotation pass
  // after it could not undo; a rotation fired on two exchanged labels
  // leaves one exchange, which the exchange pass after it undoes.
  const int rotated = exchange_stretches(set_rotations(body), body, take, fragments, labels, tolerance, slack);
  return rotated + exchange_stretches(set_pairs(body), body, take, fragments, labels, tolerance, slack, measured);
}

}  // namespace mocaplabel::robust
