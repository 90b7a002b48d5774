#include "robust/chirality_check.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "robust/label_samples.hpp"
#include "robust/rigid_fit.hpp"

namespace mocaplabel::robust {
namespace {

using label_samples::exchange_everywhere;
using label_samples::Samples;

// Tetrahedra flatter than this in the template (volume over the three edge
// lengths that span it: 1 for a right-angled corner) carry no sign.
constexpr double kMinFlatness = 0.1;
// Share of sampled frames that must show the mirror image: a joint turned
// far from the template's pose can negate a few tetrahedra for a while,
// never most of the take's frames.
constexpr double kMirrorMajority = 0.75;
// Where the segment's distances (its fit set's shape, any size) clearly
// prefer the labels as they are, the distances decide: a template of
// another build can turn the sign of a tetrahedron of small markers, not
// several distances by this factor (the exchange checks' 1 / 0.15).
constexpr double kDistanceVeto = 1.0 / 0.15;
// Frame by frame: the few best-conditioned tetrahedra of a pair (cheap enough
// for every frame), and a vote that must say mirrored by at least this share
// of its largest value (a joint far from the template's pose moves some
// tetrahedra through flat, seldom all of them the other way).
constexpr size_t kFrameTetrahedra = 4;
constexpr double kFrameMinFlatness = 0.3;
constexpr double kFrameMirrored = 0.5;

// Signed volume of (a, b, c, d) scaled to [-1, 1]; exchanging a and b
// negates it exactly (the scale uses their midpoint).
double flatness(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                const Eigen::Vector3d& d) {
  const Eigen::Vector3d m = 0.5 * (a + b);
  const double scale = (b - a).norm() * (c - m).norm() * (d - m).norm();
  if (!(scale > 0.0)) return 0.0;
  return (b - a).cross(c - a).dot(d - a) / scale;
}

struct Tetrahedron {
  int c, d;
  double sign;  // the template's flatness (signed)
};

// The markers that move with fit set i, besides its own: those of the
// segments next to it (their own and their link markers).
std::vector<int> context_markers(const BodyModel& body, size_t i) {
  const auto& sets = body.fit_sets();
  std::vector<int> out(sets[i].markers.begin(), sets[i].markers.end());
  for (size_t adj : body.adjacent_sets(i)) out.insert(out.end(), sets[adj].markers.begin(), sets[adj].markers.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<Tetrahedron> tetrahedra(const Eigen::MatrixX3d& rest, int a, int b, const std::vector<int>& context) {
  std::vector<Tetrahedron> out;
  for (size_t i = 0; i < context.size(); ++i)
    for (size_t j = i + 1; j < context.size(); ++j) {
      const int c = context[i], d = context[j];
      if (c == a || c == b || d == a || d == b) continue;
      const double v =
          flatness(rest.row(a).transpose(), rest.row(b).transpose(), rest.row(c).transpose(), rest.row(d).transpose());
      if (std::abs(v) >= kMinFlatness) out.push_back({c, d, v});
    }
  return out;
}

struct Vote {
  double mirrored_share = 0.0;  // of the frames whose weighted vote says mirrored
  double agreement = 0.0;  // mean over frames of the vote over its maximum: 1 = the template's signs
};

// The tetrahedra of pair (a, b) vote per sampled frame (where a, b and some
// tetrahedron are seen), weighted by the template's flatness.
Vote vote(const PointFrames& take, const Samples& samples, int a, int b, const std::vector<Tetrahedron>& tets) {
  int seen = 0, mirrored = 0, either = 0;
  double agreement = 0.0;
  for (size_t k = 0; k < samples.frames.size(); ++k) {
    const Index f = samples.frames[k];
    const auto& slot_of = samples.slots[k];
    const Index sa = slot_of[static_cast<size_t>(a)], sb = slot_of[static_cast<size_t>(b)];
    if (sa >= 0 || sb >= 0) ++either;
    if (sa < 0 || sb < 0) continue;
    const Eigen::Vector3d xa = take.at(f, sa), xb = take.at(f, sb);
    double v = 0.0, most = 0.0;
    for (const auto& t : tets) {
      const Index sc = slot_of[static_cast<size_t>(t.c)], sd = slot_of[static_cast<size_t>(t.d)];
      if (sc < 0 || sd < 0) continue;
      v += t.sign * flatness(xa, xb, take.at(f, sc), take.at(f, sd));
      most += t.sign * t.sign;
    }
    if (!(most > 0.0)) continue;
    ++seen;
    if (v < 0.0) ++mirrored;
    agreement += v / most;
  }
  // A take-level exchange needs the pair seen together in most frames that
  // show either: a few frames of a ghost beside a marker the subject never
  // shows must not relabel the take.
  if (seen == 0 || 2 * seen < either) return {};
  return {static_cast<double>(mirrored) / seen, agreement / seen};
}

// True when the fit set's shape fits the labels far better than with a and
// b exchanged, summed over the sampled frames that see the whole set.
bool distances_keep(const FitSet& set, const PointFrames& take, const Samples& samples, int a, int b) {
  const Eigen::Index n = static_cast<Eigen::Index>(set.markers.size());
  if (n < 3) return false;
  Eigen::Index ia = -1, ib = -1;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (set.markers[static_cast<size_t>(i)] == a) ia = i;
    if (set.markers[static_cast<size_t>(i)] == b) ib = i;
  }
  double now = 0.0, exchanged = 0.0;
  Eigen::MatrixX3d seen(n, 3);
  for (size_t k = 0; k < samples.frames.size(); ++k) {
    bool all = true;
    for (Eigen::Index i = 0; i < n && all; ++i) {
      const Index s = samples.slots[k][static_cast<size_t>(set.markers[static_cast<size_t>(i)])];
      if (s < 0) all = false;
      else seen.row(i) = take.at(samples.frames[k], s).transpose();
    }
    if (!all) continue;
    now += similarity_residual(set.shape, seen);
    seen.row(ia).swap(seen.row(ib));
    exchanged += similarity_residual(set.shape, seen);
  }
  return exchanged > kDistanceVeto * now;
}

}  // namespace

int exchange_by_chirality(const BodyModel& body, const PointFrames& take, std::int32_t* labels) {
  Samples samples(take, labels, body.marker_count());
  const Eigen::MatrixX3d& rest = body.rest();
  const auto& sets = body.fit_sets();
  int exchanged = 0;
  for (size_t si = 0; si < sets.size(); ++si) {
    const auto& set = sets[si];
    if (set.own < 2) continue;
    const std::vector<int> context = context_markers(body, si);
    struct Pair {
      int a, b;
      std::vector<Tetrahedron> tets;
      bool done = false;
    };
    std::vector<Pair> pairs;
    for (int i = 0; i < set.own; ++i)
      for (int j = i + 1; j < set.own; ++j) {
        const int a = set.markers[static_cast<size_t>(i)], b = set.markers[static_cast<size_t>(j)];
        pairs.push_back({a, b, tetrahedra(rest, a, b, context)});
      }
    // How well the segment's signs agree with the template's, over its pairs.
    auto agreement = [&]() {
      double total = 0.0;
      for (const auto& p : pairs)
        if (!p.tets.empty()) total += vote(take, samples, p.a, p.b, p.tets).agreement;
      return total;
    };
    // Of the pairs that look mirrored in most frames, the exchange after
    // which the whole segment agrees best (in a symmetric segment one
    // exchange makes other pairs look mirrored too); again until no exchange
    // helps, each pair at most once, so the loop ends.
    for (size_t round = 0; round < pairs.size(); ++round) {
      double best_total = agreement();
      Pair* best = nullptr;
      for (auto& p : pairs) {
        if (p.done || p.tets.empty() || vote(take, samples, p.a, p.b, p.tets).mirrored_share < kMirrorMajority ||
            distances_keep(set, take, samples, p.a, p.b))
          continue;
        samples.exchange(p.a, p.b);
        const double total = agreement();
        samples.exchange(p.a, p.b);
        if (total > best_total) best_total = total, best = &p;
      }
      if (best == nullptr) break;
      exchange_everywhere(take.frames * take.points, labels, best->a, best->b);
      samples.exchange(best->a, best->b);
      best->done = true;
      ++exchanged;
    }
  }
  return exchanged;
}

Index exchange_mirrored_frames(const BodyModel& body, const PointFrames& take, std::int32_t* labels) {
  const Eigen::MatrixX3d& rest = body.rest();
  const auto& sets = body.fit_sets();
  struct Pair {
    size_t set;
    Eigen::Index ia, ib;
    int a, b;
    std::vector<Tetrahedron> tets;
  };
  std::vector<Pair> pairs;
  for (size_t si = 0; si < sets.size(); ++si) {
    const auto& set = sets[si];
    if (set.own < 2 || set.markers.size() < 3) continue;
    const std::vector<int> context = context_markers(body, si);
    for (int i = 0; i < set.own; ++i)
      for (int j = i + 1; j < set.own; ++j) {
        const int a = set.markers[static_cast<size_t>(i)], b = set.markers[static_cast<size_t>(j)];
        std::vector<Tetrahedron> tets = tetrahedra(rest, a, b, context);
        std::sort(tets.begin(), tets.end(),
                  [](const Tetrahedron& x, const Tetrahedron& y) { return std::abs(x.sign) > std::abs(y.sign); });
        if (tets.size() > kFrameTetrahedra) tets.resize(kFrameTetrahedra);
        tets.erase(std::remove_if(tets.begin(), tets.end(),
                                  [](const Tetrahedron& t) { return std::abs(t.sign) < kFrameMinFlatness; }),
                   tets.end());
        if (!tets.empty()) pairs.push_back({si, i, j, a, b, std::move(tets)});
      }
  }
  Index changed = 0;
  std::vector<Index> slot_of(static_cast<size_t>(body.marker_count()));
  for (Index f = 0; f < take.frames; ++f) {
    std::int32_t* lab = labels + f * take.points;
    std::fill(slot_of.begin(), slot_of.end(), -1);
    for (Index s = 0; s < take.points; ++s)
      if (lab[s] >= 0) slot_of[static_cast<size_t>(lab[s])] = s;
    // Per segment the pair that looks most mirrored, at most one exchange
    // per segment and frame (in a three-marker segment with one exchange the
    // other pairs can look mirrored too, less so).
    for (size_t k = 0; k < pairs.size();) {
      size_t end = k;
      const Pair* best = nullptr;
      double best_vote = -kFrameMirrored;
      for (; end < pairs.size() && pairs[end].set == pairs[k].set; ++end) {
        const auto& p = pairs[end];
        const Index sa = slot_of[static_cast<size_t>(p.a)], sb = slot_of[static_cast<size_t>(p.b)];
        if (sa < 0 || sb < 0) continue;
        const Eigen::Vector3d xa = take.at(f, sa), xb = take.at(f, sb);
        double v = 0.0, most = 0.0;
        for (const auto& t : p.tets) {
          const Index sc = slot_of[static_cast<size_t>(t.c)], sd = slot_of[static_cast<size_t>(t.d)];
          if (sc < 0 || sd < 0) continue;
          v += t.sign * flatness(xa, xb, take.at(f, sc), take.at(f, sd));
          most += t.sign * t.sign;
        }
        if (most > 0.0 && v / most < best_vote) best_vote = v / most, best = &p;
      }
      k = end;
      if (best == nullptr) continue;
      const Index sa = slot_of[static_cast<size_t>(best->a)], sb = slot_of[static_cast<size_t>(best->b)];
      // Rare: only now the shape's verdict, over the fit set seen in this frame.
      const auto& set = sets[best->set];
      const Eigen::Index n = static_cast<Eigen::Index>(set.markers.size());
      Eigen::MatrixX3d seen(n, 3);
      bool all = true;
      for (Eigen::Index i = 0; i < n && all; ++i) {
        const Index s = slot_of[static_cast<size_t>(set.markers[static_cast<size_t>(i)])];
        if (s < 0) all = false;
        else seen.row(i) = take.at(f, s).transpose();
      }
      if (all) {
        const double now = similarity_residual(set.shape, seen);
        seen.row(best->ia).swap(seen.row(best->ib));
        if (similarity_residual(set.shape, seen) > kDistanceVeto * now) continue;
      }
      lab[sa] = best->b;
      lab[sb] = best->a;
      std::swap(slot_of[static_cast<size_t>(best->a)], slot_of[static_cast<size_t>(best->b)]);
      ++changed;
    }
  }
  return changed;
}

}  // namespace mocaplabel::robust
