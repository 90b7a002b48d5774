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
using label_samples::Samples;

// An exchange needs the votes of most sampled frames where the set is complete.
constexpr double kMajority = 0.6;
// Across joints distances vary with the pose: the neighbour check asks for a
// fourfold drop of the error.
constexpr double kNeighbourRatio = 0.25;

double signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d) {
  return (b - a).cross(c - a).dot(d - a);
}

}  // namespace

int exchange_by_handedness(const BodyModel& body, const PointFrames& take, std::int32_t* labels) {
  const int n_markers = body.marker_count();
  Samples samples(take, labels, n_markers);
  int exchanged = 0;
  for (const auto& set : body.fit_sets()) {
    // Exactly three own markers and the parent's: larger sets are told by
    // their distances (the neighbour check), smaller ones have no handedness.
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
