#include "mocaplabel/robust/chirality_check.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "robust/label_samples.hpp"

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
      const double v = flatness(rest.row(a).transpose(), rest.row(b).transpose(), rest.row(c).transpose(),
                                rest.row(d).transpose());
      if (std::abs(v) >= kMinFlatness) out.push_back({c, d, v});
    }
  return out;
}

// Share of the sampled frames (with a, b and some tetrahedron seen) whose
// weighted vote says the pair is mirrored.
double mirrored_share(const PointFrames& take, const Samples& samples, int a, int b,
                      const std::vector<Tetrahedron>& tets) {
  int seen = 0, mirrored = 0;
  for (size_t k = 0; k < samples.frames.size(); ++k) {
    const Index f = samples.frames[k];
    const auto& slot_of = samples.slots[k];
    const Index sa = slot_of[static_cast<size_t>(a)], sb = slot_of[static_cast<size_t>(b)];
    if (sa < 0 || sb < 0) continue;
    const Eigen::Vector3d xa = take.at(f, sa), xb = take.at(f, sb);
    double vote = 0.0;
    bool any = false;
    for (const auto& t : tets) {
      const Index sc = slot_of[static_cast<size_t>(t.c)], sd = slot_of[static_cast<size_t>(t.d)];
      if (sc < 0 || sd < 0) continue;
      vote += t.sign * flatness(xa, xb, take.at(f, sc), take.at(f, sd));
      any = true;
    }
    if (!any) continue;
    ++seen;
    if (vote < 0.0) ++mirrored;
  }
  return seen == 0 ? 0.0 : static_cast<double>(mirrored) / seen;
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
    // The most mirrored pair first, then again: after the right exchange no
    // pair of the segment is mirrored any more. Each pair at most once, so
    // the loop ends.
    for (size_t round = 0; round < pairs.size(); ++round) {
      double best_share = 0.0;
      Pair* best = nullptr;
      for (auto& p : pairs) {
        if (p.done || p.tets.empty()) continue;
        const double share = mirrored_share(take, samples, p.a, p.b, p.tets);
        if (share > best_share) best_share = share, best = &p;
      }
      if (best == nullptr || best_share < kMirrorMajority) break;
      exchange_everywhere(take.frames * take.points, labels, best->a, best->b);
      samples.exchange(best->a, best->b);
      best->done = true;
      ++exchanged;
    }
  }
  return exchanged;
}

}  // namespace mocaplabel::robust
