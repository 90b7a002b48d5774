#include "mocaplabel/robust/chain_check.hpp"

#include <algorithm>
#include <vector>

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
// exchange keeps them four times better, as in exchange_by_neighbours; most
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

struct Pair {
  int a, b;
};

// Pairs of one-marker segments joined by a fit set: the child's set borrows
// the parent's only marker.
std::vector<Pair> chain_pairs(const BodyModel& body) {
  const auto& sets = body.fit_sets();
  const auto& set_of = body.fit_set_of_marker();
  std::vector<Pair> out;
  for (const auto& set : sets) {
    if (set.own != 1 || set.markers.size() != 2) continue;
    const int parent = set.markers[1];
    const int ps = set_of[static_cast<size_t>(parent)];
    if (ps < 0 || sets[static_cast<size_t>(ps)].own != 1) continue;
    out.push_back({parent, set.markers[0]});
  }
  return out;
}

// Every two markers of one fit set (own or borrowed), once each, but the
// chain pairs (the chain check's).
std::vector<Pair> set_pairs(const BodyModel& body) {
  std::vector<Pair> out = chain_pairs(body);
  const size_t chains = out.size();
  for (const auto& set : body.fit_sets())
    for (size_t i = 0; i < set.markers.size(); ++i)
      for (size_t j = i + 1; j < set.markers.size(); ++j) {
        const int a = std::min(set.markers[i], set.markers[j]), b = std::max(set.markers[i], set.markers[j]);
        if (std::none_of(out.begin(), out.end(), [&](const Pair& p) { return (p.a == a && p.b == b) || (p.a == b && p.b == a); }))
          out.push_back({a, b});
      }
  out.erase(out.begin(), out.begin() + static_cast<long>(chains));
  return out;
}

int exchange_stretches(const std::vector<Pair>& pairs, const BodyModel& body, const PointFrames& take,
                       const std::int32_t* fragments, std::int32_t* labels, double tolerance, double slack) {
  if (pairs.empty()) return 0;
  const auto& neighbours = body.neighbours();
  auto tol = [&](const Neighbour& n) {
    const double t = tolerance + slack * n.length * (n.across_joint ? 3.0 : 1.0);
    return n.across_joint ? std::max(t, tolerance + n.spread) : t;
  };
  const int n_markers = body.marker_count();
  std::vector<Index> slot_of(static_cast<size_t>(n_markers));
  auto fill_slots = [&](Index f) {
    std::fill(slot_of.begin(), slot_of.end(), Index{-1});
    for (Index s = 0; s < take.points; ++s) {
      const std::int32_t m = labels[f * take.points + s];
      if (m >= 0 && m < n_markers) slot_of[static_cast<size_t>(m)] = s;
    }
  };
  // Squared, tolerance-scaled distance errors of marker m placed at slot s,
  // to its labeled neighbours other than `skip`, with the floor (what errors
  // of one tolerance would add); `steady`: the same to the neighbours on
  // the marker's own segment only, for the sums (distances across a joint
  // follow the pose, and summed over a stretch they would outweigh the
  // rigid ones; lengths measured on the first sweep, with spreads to admit
  // the steady joint distances, were tried: more exchanged wrongly).
  struct Errors {
    double all = 0.0, floor = 0.0, steady = 0.0, steady_floor = 0.0;
  };
  // only: every neighbour but `skip` (-1: none), or only `skip`'s entries.
  auto add_errors = [&](Index f, int m, Index s, int skip, Errors& e, bool only = false) {
    const Eigen::Vector3d x = take.at(f, s);
    for (const auto& n : neighbours[static_cast<size_t>(m)]) {
      const Index t = slot_of[static_cast<size_t>(n.marker)];
      if ((n.marker == skip) != only || t < 0) continue;
      const double off = (x - take.at(f, t)).norm() - n.length;
      const double q = off / tol(n), r = tolerance / tol(n);
      e.all += q * q;
      e.floor += r * r;
      if (n.across_joint) continue;
      const double qs = off / (tolerance + slack * n.length);
      e.steady += qs * qs;
      e.steady_floor += 1.0;
    }
  };
  // Per frame, each marker's errors at its own point to every labeled
  // neighbour, computed once (a marker is in several pairs): the pair's
  // "as labeled" errors are these less the term of the pair's other marker.
  std::vector<Errors> own(static_cast<size_t>(n_markers));
  std::vector<Index> own_frame(static_cast<size_t>(n_markers), -1);
  auto errors_as_labeled = [&](Index f, int m, Index s, int other, Errors& e) {
    Errors& o = own[static_cast<size_t>(m)];
    if (own_frame[static_cast<size_t>(m)] != f) {
      o = Errors{};
      add_errors(f, m, s, -1, o);
      own_frame[static_cast<size_t>(m)] = f;
    }
    Errors term;
    add_errors(f, m, s, other, term, true);
    e.all += o.all - term.all;
    e.floor += o.floor - term.floor;
    e.steady += o.steady - term.steady;
    e.steady_floor += o.steady_floor - term.steady_floor;
  };
  // Per pair: the first frame of the open stretch (-1: none), its votes and
  // its frames with evidence (a neighbour other than the pair's labeled).
  std::vector<Index> begin(pairs.size(), -1);
  std::vector<int> votes(pairs.size(), 0), seen(pairs.size(), 0);
  std::vector<double> sum_now(pairs.size(), 0.0), sum_swapped(pairs.size(), 0.0), sum_floor(pairs.size(), 0.0);
  // The fragments the pair's labels were on in the frame before (-1: none).
  std::vector<std::int32_t> frag_a(pairs.size(), -1), frag_b(pairs.size(), -1);
  auto fragment = [&](Index f, Index s) { return fragments ? fragments[f * take.points + s] : std::int32_t{-1}; };
  int exchanged = 0;
  auto close = [&](size_t k, Index end) {
    const Pair& p = pairs[k];
    const Index b0 = begin[k];
    const bool by_votes = seen[k] >= kMinStretch && votes[k] >= kMajority * seen[k];
    const bool by_sums = seen[k] >= kMinSumStretch && sum_swapped[k] < kSumRatio * sum_now[k] &&
                         sum_now[k] > kSumBroken * sum_floor[k];
    if (b0 >= 0 && (by_votes || by_sums)) {
      for (Index f = b0; f < end; ++f)
        for (Index s = 0; s < take.points; ++s) {
          std::int32_t& l = labels[f * take.points + s];
          if (l == p.a) l = p.b;
          else if (l == p.b) l = p.a;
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
      const Pair& p = pairs[k];
      const Index sa = slot_of[static_cast<size_t>(p.a)], sb = slot_of[static_cast<size_t>(p.b)];
      if (sa < 0 || sb < 0) {
        close(k, f);
        frag_a[k] = frag_b[k] = -1;
        continue;
      }
      // A label moved to another fragment starts a new stretch: the tracker
      // may have exchanged the two there while both were seen.
      const std::int32_t fa = fragment(f, sa), fb = fragment(f, sb);
      if (fragments && (fa < 0 || fb < 0 || fa != frag_a[k] || fb != frag_b[k])) close(k, f);
      frag_a[k] = fa;
      frag_b[k] = fb;
      if (begin[k] < 0) begin[k] = f;
      Errors now, swapped;
      errors_as_labeled(f, p.a, sa, p.b, now);
      errors_as_labeled(f, p.b, sb, p.a, now);
      if (now.floor < 1e-9) continue;  // no neighbour labeled (a difference, so not exactly 0)
      if (now.all < kQuiet * now.floor) {
        swapped = now;  // fits well as labeled: evidence for the labels (and the most frames: not worth the exchange's cost)
      } else {
        add_errors(f, p.a, sb, p.b, swapped);
        add_errors(f, p.b, sa, p.a, swapped);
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
                           std::int32_t* labels, double tolerance, double slack) {
  return exchange_stretches(set_pairs(body), body, take, fragments, labels, tolerance, slack);
}

}  // namespace mocaplabel::robust
