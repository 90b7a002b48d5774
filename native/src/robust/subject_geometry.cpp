#include "robust/subject_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace mocaplabel::robust {
namespace {

constexpr Index kMaxFrames = 2000;
constexpr size_t kMinSamples = 10;

// Share of the samples a measured spread covers (0.95 and 0.9 let the
// widened gates take wrong points on a synthetic take with 15 % gaps).
constexpr double kSpreadShare = 0.75;

double percentile(std::vector<double>& v, double share) {
  auto at = v.begin() + static_cast<long>(share * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

double median(std::vector<double>& v) {
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<Eigen::MatrixXd> measure_subject_geometry(BodyModel& body, const PointFrames& take,
                                                      const std::int32_t* labels, const float* confidence,
                                                      float min_confidence, const std::int32_t* forced) {
  const int n_markers = body.marker_count();
  const Index stride = std::max<Index>(1, take.frames / kMaxFrames);
  const auto& sets = body.fit_sets();
  // Per fit set: the sampled frames' marker positions, rows = markers of the
  // set; beside them the frames where the user corrected one of the set's
  // own markers, which measure the set alone once there are enough of them.
  std::vector<std::vector<Eigen::MatrixX3d>> samples(sets.size()), vouched(sets.size());
  std::vector<Index> slot_of(static_cast<size_t>(n_markers));
  std::vector<char> corrected(static_cast<size_t>(n_markers));
  for (Index f = 0; f < take.frames; ++f) {
    const bool sampled = f % stride == 0;
    std::fill(corrected.begin(), corrected.end(), 0);
    bool any_corrected = false;
    for (Index s = 0; forced && s < take.points; ++s) {
      const std::int32_t m = forced[take.cell(f, s)];
      if (m >= 0) corrected[static_cast<size_t>(m)] = 1, any_corrected = true;
    }
    if (!sampled && !any_corrected) continue;
    std::fill(slot_of.begin(), slot_of.end(), -1);
    for (Index s = 0; s < take.points; ++s) {
      const Index c = take.cell(f, s);
      if (labels[c] >= 0 && confidence[c] >= min_confidence) slot_of[static_cast<size_t>(labels[c])] = s;
    }
    for (size_t i = 0; i < sets.size(); ++i) {
      const auto& ms = sets[i].markers;
      if (!std::all_of(ms.begin(), ms.end(), [&](int m) { return slot_of[static_cast<size_t>(m)] >= 0; })) continue;
      const bool vouches = std::any_of(ms.begin(), ms.begin() + sets[i].own,
                                       [&](int m) { return corrected[static_cast<size_t>(m)] != 0; });
      if (!sampled && !vouches) continue;
      Eigen::MatrixX3d x(static_cast<Eigen::Index>(ms.size()), 3);
      for (size_t k = 0; k < ms.size(); ++k)
        x.row(static_cast<Eigen::Index>(k)) = take.at(f, slot_of[static_cast<size_t>(ms[k])]);
      if (vouches) vouched[i].push_back(x);
      if (sampled) samples[i].push_back(std::move(x));
    }
  }
  for (size_t i = 0; i < sets.size(); ++i)
    if (vouched[i].size() >= kMinSamples) samples[i] = std::move(vouched[i]);
  std::vector<Eigen::MatrixXd> own_spread(sets.size());
  for (size_t i = 0; i < sets.size(); ++i) {
    const auto& frames = samples[i];
    if (frames.size() < kMinSamples) continue;
    const Eigen::Index n = static_cast<Eigen::Index>(sets[i].markers.size());
    Eigen::MatrixXd lengths = Eigen::MatrixXd::Zero(n, n), spread = lengths;
    own_spread[i] = lengths;
    std::vector<double> d(frames.size()), off(frames.size());
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = a + 1; b < n; ++b) {
        for (size_t k = 0; k < frames.size(); ++k) d[k] = (frames[k].row(a) - frames[k].row(b)).norm();
        lengths(a, b) = lengths(b, a) = median(d);
        // Across the joint: how far the distance strays from its length,
        // three quarters of the samples (the rest: the joint at its
        // extremes, or a stray label the first sweep was sure of).
        for (size_t k = 0; k < frames.size(); ++k) off[k] = std::abs(d[k] - lengths(a, b));
        Eigen::MatrixXd& into = a < sets[i].own && b < sets[i].own ? own_spread[i] : spread;
        into(a, b) = into(b, a) = percentile(off, kSpreadShare);
      }
    size_t best = 0;
    double best_err = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < frames.size(); ++k) {
      double e = 0.0;
      for (Eigen::Index a = 0; a < n; ++a)
        for (Eigen::Index b = a + 1; b < n; ++b) {
          const double r = (frames[k].row(a) - frames[k].row(b)).norm() - lengths(a, b);
          e += r * r;
        }
      if (e < best_err) best_err = e, best = k;
    }
    body.set_geometry(i, frames[best], lengths, spread);
  }
  return own_spread;
}

void calibrate_rigid_lengths(BodyModel& calibrated, const BodyModel& measured,
                             const std::vector<Eigen::MatrixXd>& own_spread, double tolerance) {
  for (size_t i = 0; i < measured.fit_sets().size(); ++i) {
    if (own_spread[i].size() == 0) continue;
    const FitSet& set = measured.fit_sets()[i];
    Eigen::MatrixXd lengths = calibrated.fit_sets()[i].lengths;
    for (Eigen::Index a = 0; a < set.own; ++a)
      for (Eigen::Index b = a + 1; b < set.own; ++b)
        if (own_spread[i](a, b) <= tolerance) lengths(a, b) = lengths(b, a) = set.lengths(a, b);
    calibrated.set_geometry(i, calibrated.fit_sets()[i].shape, lengths);
  }
}

}  // namespace mocaplabel::robust
