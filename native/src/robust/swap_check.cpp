#include "mocaplabel/robust/swap_check.hpp"

#include <algorithm>
#include <vector>

#include "mocaplabel/robust/rigid_fit.hpp"

namespace mocaplabel::robust {
namespace {

constexpr Index kMaxSamples = 600;
// A frame votes for an exchange when it cuts the residual to a small part
// (a template of another subject fits either way about as badly); the
// exchange needs the votes of most sampled frames where the set is complete.
constexpr double kFrameRatio = 0.15;
constexpr double kMajority = 0.6;

std::vector<double> sorted_lengths(const Eigen::MatrixX3d& x) {
  std::vector<double> d;
  for (Eigen::Index a = 0; a < x.rows(); ++a)
    for (Eigen::Index b = a + 1; b < x.rows(); ++b) d.push_back((x.row(a) - x.row(b)).norm());
  std::sort(d.begin(), d.end());
  return d;
}

double residual(const Eigen::MatrixX3d& shape, const Eigen::MatrixX3d& seen) {
  const RigidTransform t = fit_rigid(shape, seen, {}, true);
  double r = 0.0;
  for (Eigen::Index k = 0; k < shape.rows(); ++k) r += (t.apply(shape.row(k).transpose()) - seen.row(k).transpose()).squaredNorm();
  return r;
}

}  // namespace

int exchange_mirrored_labels(const BodyModel& body, const PointFrames& take, std::int32_t* labels) {
  const int n_markers = body.marker_count();
  const Index stride = std::max<Index>(1, take.frames / kMaxSamples);
  std::vector<Index> slot_of(static_cast<size_t>(n_markers));
  int exchanged = 0;
  for (const auto& set : body.fit_sets()) {
    // Three or more own markers: their own shape decides (the parent's
    // marker moves with the joint). Two: with the parent's marker, the
    // triangle's unequal sides decide.
    if (set.own < 2) continue;
    const int own = set.own;
    const size_t used = own >= 3 ? static_cast<size_t>(own) : set.markers.size();
    if (used < 3) continue;
    const Eigen::MatrixX3d shape = set.shape.topRows(static_cast<Eigen::Index>(used));
    std::vector<int> votes(static_cast<size_t>(own * own), 0);
    // The set's distances regardless of labels, per sampled frame: tells
    // whether the template has this subject's shape at all.
    std::vector<std::vector<double>> lengths_seen;
    int complete = 0;
    Eigen::MatrixX3d seen(static_cast<Eigen::Index>(used), 3);
    for (Index f = 0; f < take.frames; f += stride) {
      std::fill(slot_of.begin(), slot_of.end(), -1);
      for (Index s = 0; s < take.points; ++s) {
        const std::int32_t m = labels[f * take.points + s];
        if (m >= 0) slot_of[static_cast<size_t>(m)] = s;
      }
      bool all = true;
      for (size_t i = 0; i < used && all; ++i) {
        const Index s = slot_of[static_cast<size_t>(set.markers[i])];
        if (s < 0) all = false;
        else seen.row(static_cast<Eigen::Index>(i)) = take.at(f, s).transpose();
      }
      if (!all) continue;
      ++complete;
      lengths_seen.push_back(sorted_lengths(seen));
      const double now = residual(shape, seen);
      for (int a = 0; a < own; ++a)
        for (int b = a + 1; b < own; ++b) {
          seen.row(a).swap(seen.row(b));
          if (residual(shape, seen) < kFrameRatio * now) ++votes[static_cast<size_t>(a * own + b)];
          seen.row(a).swap(seen.row(b));
        }
    }
    if (complete == 0) continue;
    // The most voted pair only: one exchange per set and take.
    int best = -1, best_votes = 0;
    for (int k = 0; k < own * own; ++k)
      if (votes[static_cast<size_t>(k)] > best_votes) best_votes = votes[static_cast<size_t>(k)], best = k;
    if (best < 0 || best_votes < kMajority * complete) continue;
    const int ia = best / own, ib = best % own;
    // Trust the vote only when the template's distances match the subject's
    // better than half of what the exchange changes them by.
    const std::vector<double> reference = sorted_lengths(shape);
    double mismatch = 0.0;
    for (size_t k = 0; k < reference.size(); ++k) {
      std::vector<double> v;
      for (const auto& l : lengths_seen) v.push_back(l[k]);
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      mismatch = std::max(mismatch, std::abs(v[v.size() / 2] - reference[k]));
    }
    double separation = 0.0;
    for (Eigen::Index k = 0; k < shape.rows(); ++k) {
      if (k == ia || k == ib) continue;
      separation = std::max(separation, std::abs((shape.row(ia) - shape.row(k)).norm() - (shape.row(ib) - shape.row(k)).norm()));
    }
    if (mismatch >= 0.5 * separation) continue;
    const int ma = set.markers[static_cast<size_t>(ia)], mb = set.markers[static_cast<size_t>(ib)];
    const Index cells = take.frames * take.points;
    for (Index c = 0; c < cells; ++c) {
      if (labels[c] == ma) labels[c] = mb;
      else if (labels[c] == mb) labels[c] = ma;
    }
    ++exchanged;
  }
  return exchanged;
}

}  // namespace mocaplabel::robust
