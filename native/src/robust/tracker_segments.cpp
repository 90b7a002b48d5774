// The tracker's per-segment stages: rigid fill of hidden markers, the shape
// check of a segment's labels, and re-finding hidden markers from distances.
#include <algorithm>
#include <cmath>
#include <limits>

#include "robust/rigid_fit.hpp"
#include "robust/structure_search.hpp"
#include "robust/tracker.hpp"
#include "robust/tracker_constants.hpp"

namespace mocaplabel::robust {

using tracker_detail::kExchangeRatio;
using tracker_detail::kRecentFrames;

void Tracker::stage_rigid_fill(size_t set_index) {
  const FitSet& set = body_.fit_sets()[set_index];
  std::vector<int> seen, missing;
  for (size_t i = 0; i < set.markers.size(); ++i) {
    const int m = set.markers[i];
    if (point_of_marker_[m] >= 0) seen.push_back(static_cast<int>(i));
    else if (static_cast<int>(i) < set.own) missing.push_back(static_cast<int>(i));
  }
  if (missing.empty() || seen.size() < 3) return;
  Eigen::MatrixX3d src(static_cast<Eigen::Index>(seen.size()), 3), dst(src.rows(), 3);
  for (size_t k = 0; k < seen.size(); ++k) {
    src.row(static_cast<Eigen::Index>(k)) = set.shape.row(seen[k]);
    dst.row(static_cast<Eigen::Index>(k)) = frame_.xyz.row(point_of_marker_[set.markers[static_cast<size_t>(seen[k])]]);
  }
  const RigidTransform pose = fit_rigid(src, dst, {});
  // A segment whose visible markers do not fit its shape cannot predict.
  double worst = 0.0;
  for (size_t k = 0; k < seen.size(); ++k)
    worst = std::max(worst, (pose.apply(src.row(static_cast<Eigen::Index>(k)).transpose()) -
                             dst.row(static_cast<Eigen::Index>(k)).transpose())
                                .norm());
  if (worst > fill_gate_) return;
  // The gate follows how well the fit predicts: a hidden marker must fit the
  // segment's shape as closely as verify_segment asks of its visible labels,
  // widened by what the visible mates miss (fill_gate is the bound).
  const double gate = std::min(fill_gate_, std::max(1.5 * length_tol_, 5.0 * worst));
  edges_.clear();
  std::vector<int> rows;
  const double g2 = gate * gate;
  // A point held by another segment's marker that none of its own mates
  // confirms may be this hidden marker's: an acromion's point that took the
  // elbow's label while the arm was hidden sits exactly where the torso's
  // visible markers put the acromion, and nothing holds the elbow there.
  std::vector<std::pair<int, int>> taken;  // (point, its holder) offered to the fill
  for (int i : missing) {
    const int m = set.markers[static_cast<size_t>(i)];
    predicted_[m] = pose.apply(set.shape.row(i).transpose());
    estimate_[m] = predicted_[m];
    estimated_[m] = 1;
    fill_gate_of_[static_cast<size_t>(m)] = gate;
    rows.push_back(m);
    for (Index p = 0; p < frame_.size(); ++p) {
      const int holder = marker_of_point_[static_cast<size_t>(p)];
      if (holder >= 0 && (own_marker(set, holder) || !unconfirmed(holder))) continue;
      const double d2 = (frame_.xyz.row(p).transpose() - predicted_[m]).squaredNorm() / g2;
      if (d2 >= 1.0) continue;
      edges_.push_back({m, static_cast<int>(p), d2});
      if (holder >= 0) taken.push_back({static_cast<int>(p), holder});
    }
  }
  for (const auto& [p, holder] : taken) marker_of_point_[static_cast<size_t>(p)] = -1;
  assign_components(rows, 1);
  // The rigid fit may lean on a parent marker across a joint: keep only
  // matches whose distances to the segment's own markers hold.
  for (int m : rows) {
    const int p = point_of_marker_[static_cast<size_t>(m)];
    if (p < 0 || distances_agree(m, p)) continue;
    point_of_marker_[static_cast<size_t>(m)] = -1;
    marker_of_point_[static_cast<size_t>(p)] = -1;
    conf_[static_cast<size_t>(m)] = 0.0f;
  }
  // A holder whose point went to the hidden marker is hidden now (its own
  // segment re-finds it later in this frame); otherwise it keeps its point.
  for (const auto& [p, holder] : taken) {
    if (point_of_marker_[static_cast<size_t>(holder)] != p) continue;  // already settled
    const int now = marker_of_point_[static_cast<size_t>(p)];
    if (now >= 0 && now != holder) {
      point_of_marker_[static_cast<size_t>(holder)] = -1;
      conf_[static_cast<size_t>(holder)] = 0.0f;
      tracked_[static_cast<size_t>(holder)] = 0;
    } else {
      marker_of_point_[static_cast<size_t>(p)] = holder;
    }
  }
}

bool Tracker::own_marker(const FitSet& set, int marker) {
  for (int i = 0; i < set.own; ++i)
    if (set.markers[static_cast<size_t>(i)] == marker) return true;
  return false;
}

bool Tracker::unconfirmed(int marker) const {
  const int p = point_of_marker_[static_cast<size_t>(marker)];
  for (const auto& n : body_.neighbours()[static_cast<size_t>(marker)]) {
    const int q = point_of_marker_[static_cast<size_t>(n.marker)];
    if (q < 0 || n.across_joint) continue;
    const double d = (frame_.xyz.row(p) - frame_.xyz.row(q)).norm();
    if (std::abs(d - n.length) <= tolerance(n)) return false;
  }
  return true;
}

void Tracker::verify_segment(size_t set_index, Index t, int dir) {
  const FitSet& set = body_.fit_sets()[set_index];
  // Only where labels may have slid along the segment: a marker of it hidden
  // now or just before. Elsewhere every marker simply followed its track.
  std::vector<int> rows;
  bool doubtful = false;
  for (int i = 0; i < set.own; ++i) {
    const int m = set.markers[static_cast<size_t>(i)];
    if (point_of_marker_[static_cast<size_t>(m)] >= 0) rows.push_back(i);
    else doubtful = true;
    if (state_[static_cast<size_t>(m)].last_seen != t - dir) doubtful = true;
  }
  if (!doubtful || rows.size() < 3) return;
  const double limit = 1.5 * length_tol_;
  auto residuals = [&](const std::vector<int>& use, std::vector<double>& out) {
    Eigen::MatrixX3d src(static_cast<Eigen::Index>(use.size()), 3), dst(src.rows(), 3);
    for (size_t k = 0; k < use.size(); ++k) {
      src.row(static_cast<Eigen::Index>(k)) = set.shape.row(use[k]);
      dst.row(static_cast<Eigen::Index>(k)) =
          frame_.xyz.row(point_of_marker_[static_cast<size_t>(set.markers[static_cast<size_t>(use[k])])]);
    }
    const RigidTransform pose = fit_rigid(src, dst, {});
    out.resize(rows.size());
    double worst = 0.0;
    for (size_t k = 0; k < rows.size(); ++k) {
      const int m = set.markers[static_cast<size_t>(rows[k])];
      out[k] = (pose.apply(set.shape.row(rows[k]).transpose()) -
                frame_.xyz.row(point_of_marker_[static_cast<size_t>(m)]).transpose())
                   .norm();
      worst = std::max(worst, out[k]);
    }
    return worst;
  };
  std::vector<double> res;
  if (residuals(rows, res) <= limit) {
    if (check_exchanges_) undo_exchange(set, rows, res);
    return;
  }
  // Some labels do not fit: find the three that fit each other best, keep
  // the labels that agree with them, free the others for re-finding.
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_res, tmp;
  const size_t n = rows.size();
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b)
      for (size_t c = b + 1; c < n; ++c) {
        residuals({rows[a], rows[b], rows[c]}, tmp);
        double sum = 0.0;
        for (double r : tmp) sum += std::min(r, limit);
        if (sum < best) best = sum, best_res = tmp;
      }
  for (size_t k = 0; k < n; ++k) {
    if (best_res[k] <= limit) continue;
    const int m = set.markers[static_cast<size_t>(rows[k])];
    const int p = point_of_marker_[static_cast<size_t>(m)];
    point_of_marker_[static_cast<size_t>(m)] = -1;
    marker_of_point_[static_cast<size_t>(p)] = -1;
    conf_[static_cast<size_t>(m)] = 0.0f;
  }
}

void Tracker::undo_exchange(const FitSet& set, const std::vector<int>& rows, const std::vector<double>& res) {
  // Measured shapes know the subject's handedness and side lengths: two
  // labels the wrong way round fit far worse than exchanged. A residual at
  // noise level leaves nothing to decide.
  double now = 0.0;
  for (double r : res) now += r * r;
  if (now < 0.01 * length_tol_ * length_tol_) return;
  Eigen::MatrixX3d src(static_cast<Eigen::Index>(rows.size()), 3), dst(src.rows(), 3);
  for (size_t k = 0; k < rows.size(); ++k) {
    src.row(static_cast<Eigen::Index>(k)) = set.shape.row(rows[k]);
    dst.row(static_cast<Eigen::Index>(k)) =
        frame_.xyz.row(point_of_marker_[static_cast<size_t>(set.markers[static_cast<size_t>(rows[k])])]);
  }
  auto fit = [&](const Eigen::MatrixX3d& d) {
    const RigidTransform t = fit_rigid(src, d, {});
    double r = 0.0;
    for (Eigen::Index k = 0; k < src.rows(); ++k)
      r += (t.apply(src.row(k).transpose()) - d.row(k).transpose()).squaredNorm();
    return r;
  };
  double best = kExchangeRatio * now;
  int ba = -1, bb = -1;
  for (Eigen::Index a = 0; a < dst.rows(); ++a)
    for (Eigen::Index b = a + 1; b < dst.rows(); ++b) {
      dst.row(a).swap(dst.row(b));
      const double r = fit(dst);
      dst.row(a).swap(dst.row(b));
      if (r < best) best = r, ba = static_cast<int>(a), bb = static_cast<int>(b);
    }
  if (ba < 0) return;
  const int ma = set.markers[static_cast<size_t>(rows[static_cast<size_t>(ba)])];
  const int mb = set.markers[static_cast<size_t>(rows[static_cast<size_t>(bb)])];
  std::swap(point_of_marker_[static_cast<size_t>(ma)], point_of_marker_[static_cast<size_t>(mb)]);
  marker_of_point_[static_cast<size_t>(point_of_marker_[static_cast<size_t>(ma)])] = ma;
  marker_of_point_[static_cast<size_t>(point_of_marker_[static_cast<size_t>(mb)])] = mb;
  // The tracks were following the wrong points: restart their velocities.
  state_[static_cast<size_t>(ma)].has_vel = state_[static_cast<size_t>(mb)].has_vel = false;
}

double Tracker::tolerance(const Neighbour& n) const { return distance_tolerance(n, length_tol_, params_.length_slack); }

bool Tracker::distances_agree(int marker, Index row) const {
  for (const auto& n : body_.neighbours()[static_cast<size_t>(marker)]) {
    const int p = point_of_marker_[static_cast<size_t>(n.marker)];
    if (p < 0 || n.across_joint) continue;
    const double d = (frame_.xyz.row(row) - frame_.xyz.row(p)).norm();
    if (std::abs(d - n.length) > tolerance(n)) return false;
  }
  return true;
}

void Tracker::stage_structure(size_t set_index) {
  // The set's hidden markers together with those of the segments hanging
  // from it: a whole limb coming back is found as one (the elbow is held by
  // the shoulder and by the wrist markers at once).
  std::vector<int> missing;
  auto add_hidden = [&](const FitSet& set) {
    for (int i = 0; i < set.own; ++i) {
      const int m = set.markers[static_cast<size_t>(i)];
      if (point_of_marker_[static_cast<size_t>(m)] < 0) missing.push_back(m);
    }
  };
  const auto& sets = body_.fit_sets();
  add_hidden(sets[set_index]);
  if (missing.empty()) return;
  for (size_t c : children_[set_index]) add_hidden(sets[c]);
  const auto& nbs = body_.neighbours();
  StructureQuery q;
  const size_t k = missing.size();
  q.known.resize(k);
  q.need.resize(k);
  q.pair_length = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
  q.pair_tolerance = q.pair_length;
  bool anchored = false;
  std::vector<char> recent(k, 0);
  for (size_t i = 0; i < k; ++i) {
    for (const auto& n : nbs[static_cast<size_t>(missing[i])]) {
      const int p = point_of_marker_[static_cast<size_t>(n.marker)];
      if (p >= 0) {
        q.known[i].push_back({frame_.xyz.row(p).transpose(), n.length, tolerance(n)});
        continue;
      }
      const auto j = std::find(missing.begin(), missing.end(), n.marker) - missing.begin();
      if (static_cast<size_t>(j) == k) continue;
      q.pair_length(static_cast<Eigen::Index>(i), j) = n.length;
      q.pair_tolerance(static_cast<Eigen::Index>(i), j) = tolerance(n);
    }
    // Seen a short while ago: it must come back near where its track was
    // heading (the gate widens with the time hidden). This tells apart
    // markers whose distances to the rest are alike.
    const auto& st = state_[static_cast<size_t>(missing[i])];
    const Index hidden = st.ever ? std::abs(t_ - st.last_seen) : 0;
    recent[i] = st.ever && hidden <= kRecentFrames;
    if (recent[i]) {
      const Eigen::Vector3d heading =
          st.has_vel ? Eigen::Vector3d(st.pos + st.vel * static_cast<double>(hidden)) : st.pos;
      q.known[i].push_back({heading, 0.0, track_gate_ * (1.0 + 0.5 * static_cast<double>(hidden))});
      // Where the distances fit two markers alike (a returning point wanted
      // by two hidden mates of a shank), the one whose own track heads
      // there takes it: the heading's error also counts on the track's own
      // gate (how well it has been predicted), widened with each frame hidden.
      q.known[i].back().choice_scale = track_own_gate(st) * static_cast<double>(std::max<Index>(hidden, 1));
    }
    // The segment's rigid fit predicted it this frame and found nothing in
    // its gate: a find from distances must still be near that prediction,
    // within half as much again (soft tissue the fit's gate missed), not
    // anywhere the distances allow (a ghost beside the hidden marker).
    if (estimated_[static_cast<size_t>(missing[i])])
      q.known[i].push_back(
          {predicted_[static_cast<size_t>(missing[i])], 0.0, 1.5 * fill_gate_of_[static_cast<size_t>(missing[i])]});
    anchored = anchored || !q.known[i].empty();
    q.need[i] = std::min<int>(2, static_cast<int>(nbs[static_cast<size_t>(missing[i])].size()));
  }
  // Without a labeled marker to hang from, a match would float anywhere.
  if (!anchored) return;
  for (Index p = 0; p < frame_.size(); ++p)
    if (marker_of_point_[static_cast<size_t>(p)] < 0) q.free_points.push_back(static_cast<int>(p));
  if (q.free_points.empty()) return;
  const auto found = search_structure(q, frame_.xyz);
  for (size_t i = 0; i < k; ++i) {
    if (found.point[i] < 0) continue;
    point_of_marker_[static_cast<size_t>(missing[i])] = found.point[i];
    marker_of_point_[static_cast<size_t>(found.point[i])] = missing[i];
    conf_[static_cast<size_t>(missing[i])] = static_cast<float>(0.6 * found.quality[i]);
    // Found without its own track's word: to be confirmed by what follows.
    by_structure_[static_cast<size_t>(missing[i])] = recent[i] ? 0 : 1;
  }
}

}  // namespace mocaplabel::robust
