#include "robust/swap_check.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>
#include <vector>

#include "robust/label_samples.hpp"
#include "robust/rigid_fit.hpp"

namespace mocaplabel::robust {
namespace {

using label_samples::exchange_everywhere;
using label_samples::relabel_everywhere;
using label_samples::Samples;

// A frame votes for an exchange when it cuts the residual to a small part
// (a template of another subject fits either way about as badly); the
// exchange needs the votes of most sampled frames where the set is complete.
constexpr double kFrameRatio = 0.15;
constexpr double kMajority = 0.6;
// Across joints distances vary with the pose, so the neighbour check asks
// for a fourfold drop of the error rather than the shape check's 1/0.15.
constexpr double kNeighbourRatio = 0.25;

std::vector<double> sorted_lengths(const Eigen::MatrixX3d& x) {
  std::vector<double> d;
  for (Eigen::Index a = 0; a < x.rows(); ++a)
    for (Eigen::Index b = a + 1; b < x.rows(); ++b) d.push_back((x.row(a) - x.row(b)).norm());
  std::sort(d.begin(), d.end());
  return d;
}

// A hypothesis about a fit set's labels: the point labeled with row
// sources[t]'s marker is really row rows[t]'s marker.
struct Relabeling {
  std::vector<int> rows, sources;
};

// Every exchange of two own rows, then every rotation of three rows among
// the first `used` (3! - 1 - 3 = 2 per triple): a template of another build
// can leave three markers of a segment labeled round, which no exchange of
// two undoes. Fit sets have few markers, so the 3! orders stay cheap.
std::vector<Relabeling> relabelings(int own, int used) {
  std::vector<Relabeling> out;
  for (int a = 0; a < own; ++a)
    for (int b = a + 1; b < own; ++b) out.push_back({{a, b}, {b, a}});
  for (int a = 0; a < used; ++a)
    for (int b = a + 1; b < used; ++b)
      for (int c = b + 1; c < used; ++c) {
        if ((a < own) + (b < own) + (c < own) < 2) continue;  // at least two of the segment's own
        out.push_back({{a, b, c}, {b, c, a}});
        out.push_back({{a, b, c}, {c, a, b}});
      }
  return out;
}

Eigen::MatrixX3d relabeled(const Eigen::MatrixX3d& seen, const Relabeling& r) {
  Eigen::MatrixX3d out = seen;
  for (size_t t = 0; t < r.rows.size(); ++t) out.row(r.rows[t]) = seen.row(r.sources[t]);
  return out;
}

// The largest change of a template distance that the relabeling makes.
double separation(const Eigen::MatrixX3d& shape, const Relabeling& r) {
  std::vector<Eigen::Index> source(static_cast<size_t>(shape.rows()));
  for (Eigen::Index i = 0; i < shape.rows(); ++i) source[static_cast<size_t>(i)] = i;
  for (size_t t = 0; t < r.rows.size(); ++t) source[static_cast<size_t>(r.rows[t])] = r.sources[t];
  double out = 0.0;
  for (Eigen::Index i = 0; i < shape.rows(); ++i)
    for (Eigen::Index j = i + 1; j < shape.rows(); ++j) {
      const double now = (shape.row(i) - shape.row(j)).norm();
      const double then =
          (shape.row(source[static_cast<size_t>(i)]) - shape.row(source[static_cast<size_t>(j)])).norm();
      out = std::max(out, std::abs(now - then));
    }
  return out;
}

double signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d) {
  return (b - a).cross(c - a).dot(d - a);
}

}  // namespace

int exchange_mirrored_labels(const BodyModel& body, const PointFrames& take, std::int32_t* labels) {
  const int n_markers = body.marker_count();
  Samples samples(take, labels, n_markers);
  int exchanged = 0;
  for (const auto& set : body.fit_sets()) {
    // Three or more own markers: their own shape decides (the parent's
    // marker moves with the joint). Two: with the parent's marker, the
    // triangle's unequal sides decide.
    if (set.own < 2) continue;
    const size_t used = set.own >= 3 ? static_cast<size_t>(set.own) : set.markers.size();
    if (used < 3) continue;
    const Eigen::MatrixX3d shape = set.shape.topRows(static_cast<Eigen::Index>(used));
    const std::vector<Relabeling> candidates = relabelings(set.own, static_cast<int>(used));
    std::vector<int> votes(candidates.size(), 0);
    std::vector<double> residuals(candidates.size(), 0.0);
    // The set's distances regardless of labels, per sampled frame: tells
    // whether the template has this subject's shape at all.
    std::vector<std::vector<double>> lengths_seen;
    int complete = 0;
    Eigen::MatrixX3d seen(static_cast<Eigen::Index>(used), 3);
    for (size_t k = 0; k < samples.frames.size(); ++k) {
      const Index f = samples.frames[k];
      const auto& slot_of = samples.slots[k];
      bool all = true;
      for (size_t i = 0; i < used && all; ++i) {
        const Index s = slot_of[static_cast<size_t>(set.markers[i])];
        if (s < 0) all = false;
        else seen.row(static_cast<Eigen::Index>(i)) = take.at(f, s).transpose();
      }
      if (!all) continue;
      ++complete;
      lengths_seen.push_back(sorted_lengths(seen));
      const double now = similarity_residual(shape, seen);
      for (size_t c = 0; c < candidates.size(); ++c) {
        const double r = similarity_residual(shape, relabeled(seen, candidates[c]));
        residuals[c] += r;
        if (r < kFrameRatio * now) ++votes[c];
      }
    }
    if (complete == 0) continue;
    // The most voted relabeling only, one per set and take. A rotation of
    // three is also cut by the exchange that puts one of them right: on a
    // tie the one that fits best wins.
    size_t best = 0;
    for (size_t c = 1; c < candidates.size(); ++c)
      if (votes[c] > votes[best] || (votes[c] == votes[best] && residuals[c] < residuals[best])) best = c;
    if (votes[best] == 0 || votes[best] < kMajority * complete) continue;
    const Relabeling& chosen = candidates[best];
    // Trust the vote only when the template's distances match the subject's
    // better than half of what the relabeling changes them by.
    const std::vector<double> reference = sorted_lengths(shape);
    double mismatch = 0.0;
    for (size_t k = 0; k < reference.size(); ++k) {
      std::vector<double> v;
      for (const auto& l : lengths_seen) v.push_back(l[k]);
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      mismatch = std::max(mismatch, std::abs(v[v.size() / 2] - reference[k]));
    }
    if (mismatch >= 0.5 * separation(shape, chosen)) continue;
    std::vector<int> from, to;
    for (size_t t = 0; t < chosen.rows.size(); ++t) {
      from.push_back(set.markers[static_cast<size_t>(chosen.sources[t])]);
      to.push_back(set.markers[static_cast<size_t>(chosen.rows[t])]);
    }
    relabel_everywhere(take.frames * take.points, labels, from, to);
    samples.relabel(from, to);
    ++exchanged;
  }
  return exchanged;
}

int exchange_by_handedness(const BodyModel& body, const PointFrames& take, std::int32_t* labels) {
  const int n_markers = body.marker_count();
  Samples samples(take, labels, n_markers);
  int exchanged = 0;
  for (const auto& set : body.fit_sets()) {
    // Exactly three own markers and the parent's: larger sets are handled by
    // their rigid shape, smaller ones have no handedness.
    if (set.own != 3 || set.markers.size() != 4) continue;
    const Eigen::MatrixX3d& ref = set.shape;
    const double v0 =
        signed_volume(ref.row(0).transpose(), ref.row(1).transpose(), ref.row(2).transpose(), ref.row(3).transpose());
    double size = 0.0;
    for (Eigen::Index k = 1; k < 4; ++k) size = std::max(size, (ref.row(k) - ref.row(0)).norm());
    // Nearly flat: the sign would be noise.
    if (std::abs(v0) < 0.02 * size * size * size) continue;
    int seen = 0, flipped = 0;
    Eigen::MatrixX3d x(4, 3);
    for (size_t k = 0; k < samples.frames.size(); ++k) {
      const Index f = samples.frames[k];
      const auto& slot_of = samples.slots[k];
      bool all = true;
      for (Eigen::Index r = 0; r < 4 && all; ++r) {
        const Index s = slot_of[static_cast<size_t>(set.markers[static_cast<size_t>(r)])];
        if (s < 0) all = false;
        else x.row(r) = take.at(f, s).transpose();
      }
      if (!all) continue;
      ++seen;
      const double v =
          signed_volume(x.row(0).transpose(), x.row(1).transpose(), x.row(2).transpose(), x.row(3).transpose());
      if (v * v0 < 0.0) ++flipped;
    }
    if (seen == 0 || flipped < kMajority * seen) continue;
    // Which pair: the exchange after which the own markers fit the shape best
    // (scale free), summed over the sampled frames.
    double best = std::numeric_limits<double>::infinity();
    int ba = -1, bb = -1;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        double total = 0.0;
        for (size_t k = 0; k < samples.frames.size(); ++k) {
          const Index f = samples.frames[k];
          const auto& slot_of = samples.slots[k];
          Eigen::MatrixX3d own(3, 3);
          bool all = true;
          for (int r = 0; r < 3 && all; ++r) {
            const int src = r == i ? j : (r == j ? i : r);
            const Index s = slot_of[static_cast<size_t>(set.markers[static_cast<size_t>(src)])];
            if (s < 0) all = false;
            else own.row(r) = take.at(f, s).transpose();
          }
          if (all) total += similarity_residual(ref.topRows(3), own);
        }
        if (total < best)
          best = total, ba = set.markers[static_cast<size_t>(i)], bb = set.markers[static_cast<size_t>(j)];
      }
    if (ba < 0) continue;
    exchange_everywhere(take.frames * take.points, labels, ba, bb);
    samples.exchange(ba, bb);
    ++exchanged;
  }
  return exchanged;
}

int exchange_by_neighbours(const BodyModel& body, const PointFrames& take, std::int32_t* labels, double tolerance,
                           double slack) {
  const int n_markers = body.marker_count();
  Samples samples(take, labels, n_markers);
  const auto& sets = body.fit_sets();
  const Eigen::MatrixX3d rest = body.rest() * body.scale();
  int exchanged = 0;
  for (size_t si = 0; si < sets.size(); ++si) {
    const auto& set = sets[si];
    if (set.own < 2) continue;
    // References: the markers of the segment itself and of the segments next
    // to it, at their template distances; across a joint the tolerance is loose.
    struct Ref {
      int marker;
      bool joint;
    };
    std::vector<Ref> refs;
    for (int i = 0; i < set.own; ++i) refs.push_back({set.markers[static_cast<size_t>(i)], false});
    for (size_t adj : body.adjacent_sets(si))
      for (int i = 0; i < sets[adj].own; ++i) refs.push_back({sets[adj].markers[static_cast<size_t>(i)], true});
    auto error_at = [&](const std::vector<Index>& slot_of, int m, const Eigen::Vector3d& x, int skip, Index f,
                        int* used) {
      double e = 0.0;
      for (const auto& r : refs) {
        const Index s = slot_of[static_cast<size_t>(r.marker)];
        if (s < 0 || r.marker == m || r.marker == skip) continue;
        const double length = (rest.row(m) - rest.row(r.marker)).norm();
        const double tol = distance_tolerance(length, r.joint, tolerance, slack);
        const double q = ((x - take.at(f, s)).norm() - length) / tol;
        e += q * q;
        ++*used;
      }
      return e;
    };
    for (int i = 0; i < set.own; ++i)
      for (int j = i + 1; j < set.own; ++j) {
        const int a = set.markers[static_cast<size_t>(i)], b = set.markers[static_cast<size_t>(j)];
        int both = 0, votes = 0;
        for (size_t k = 0; k < samples.frames.size(); ++k) {
          const Index f = samples.frames[k];
          const auto& slot_of = samples.slots[k];
          const Index sa = slot_of[static_cast<size_t>(a)], sb = slot_of[static_cast<size_t>(b)];
          if (sa < 0 && sb < 0) continue;
          int used = 0, unused = 0;
          double now = 0.0, swapped = 0.0;
          if (sa >= 0 && sb >= 0) {
            const Eigen::Vector3d xa = take.at(f, sa), xb = take.at(f, sb);
            now = error_at(slot_of, a, xa, b, f, &used) + error_at(slot_of, b, xb, a, f, &used);
            swapped = error_at(slot_of, a, xb, b, f, &unused) + error_at(slot_of, b, xa, a, f, &unused);
          } else {
            // One of the two unlabeled (hidden, or never seen in the take): is
            // the labeled point the other marker? (an elbow labeled as the
            // biceps marker the subject does not wear)
            const int m = sa >= 0 ? a : b, o = sa >= 0 ? b : a;
            const Eigen::Vector3d x = take.at(f, sa >= 0 ? sa : sb);
            now = error_at(slot_of, m, x, o, f, &used);
            swapped = error_at(slot_of, o, x, m, f, &unused);
          }
          if (used == 0) continue;
          ++both;
          // Clearly broken now (a quarter of the tolerance squared per distance
          // on average), and kept far better when exchanged.
          if (now > 0.25 * static_cast<double>(used) && swapped < kNeighbourRatio * now) ++votes;
        }
        if (both == 0 || votes < kMajority * both) continue;
        exchange_everywhere(take.frames * take.points, labels, a, b);
        samples.exchange(a, b);
        ++exchanged;
      }
  }
  return exchanged;
}

}  // namespace mocaplabel::robust
