#include "robust/tracker.hpp"

#include "robust/tracker_constants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mocaplabel/core/corrections.hpp"
#include "robust/assignment.hpp"
#include "robust/initialisation.hpp"
#include "robust/rigid_fit.hpp"
#include "robust/structure_search.hpp"

namespace mocaplabel::robust {

using tracker_detail::kLongestReinitWait;
using tracker_detail::match_confidence;

namespace {

int find_root(std::vector<int>& uf, int a) {
  while (uf[a] != a) a = uf[a] = uf[uf[a]];
  return a;
}

}  // namespace

Tracker::Tracker(const BodyModel& body, const BodyModel& templ, const PointFrames& take, const std::int32_t* fragments,
                 const RobustParams& params, const Eigen::Vector3d& up)
    : body_(body),
      templ_(templ),
      take_(take),
      fragments_(fragments),
      params_(params),
      up_(up),
      track_gate_(params.track_gate * body.height()),
      fill_gate_(params.fill_gate * body.height()),
      length_tol_(params.length_tolerance * body.height()) {
  const int m = body.marker_count();
  state_.resize(m);
  point_of_marker_.assign(m, -1);
  conf_.assign(m, 0.0f);
  estimate_.assign(m, Eigen::Vector3d::Zero());
  estimated_.assign(m, 0);
  fill_gate_of_.assign(m, 0.0);
  tracked_.assign(m, 0);
  by_structure_.assign(m, 0);
  predicted_.assign(m, Eigen::Vector3d::Zero());
  const auto& sets = body.fit_sets();
  children_.resize(sets.size());
  for (size_t c = 0; c < sets.size(); ++c) {
    if (static_cast<int>(sets[c].markers.size()) == sets[c].own) continue;
    const int parent = body.fit_set_of_marker()[static_cast<size_t>(sets[c].markers.back())];
    if (parent >= 0) children_[static_cast<size_t>(parent)].push_back(c);
  }
}

int Tracker::linked_marker(Index row) const {
  const std::int32_t f = point_fragment_[static_cast<size_t>(row)];
  if (f < 0) return -1;
  auto it = std::lower_bound(prev_fragments_.begin(), prev_fragments_.end(), std::make_pair(f, -1));
  return it != prev_fragments_.end() && it->first == f ? it->second : -1;
}

void Tracker::sweep(Index from, Index to_fwd, Index to_bwd, const SweepOutput& out,
                    const std::function<void()>& after_frame) {
  seed(from, +1, out);
  for (Index t = from + 1; t <= to_fwd; ++t) {
    step(t, +1, out);
    if (after_frame) after_frame();
  }
  seed(from, -1, out);
  for (Index t = from - 1; t >= to_bwd; --t) {
    step(t, -1, out);
    if (after_frame) after_frame();
  }
}

void Tracker::seed(Index frame, int dir, const SweepOutput& out) {
  gather_frame(take_, frame, frame_);
  const int n_markers = body_.marker_count();
  std::fill(point_of_marker_.begin(), point_of_marker_.end(), -1);
  marker_of_point_.assign(static_cast<size_t>(frame_.size()), -1);
  point_fragment_.assign(static_cast<size_t>(frame_.size()), -1);
  for (Index i = 0; i < frame_.size(); ++i) {
    const Index cell = frame * take_.points + frame_.slots[static_cast<size_t>(i)];
    const int m = out.labels[cell];
    if (fragments_) point_fragment_[static_cast<size_t>(i)] = fragments_[cell];
    if (m < 0 || m >= n_markers) continue;
    point_of_marker_[m] = static_cast<int>(i);
    marker_of_point_[static_cast<size_t>(i)] = m;
    conf_[m] = out.confidence[cell];
  }
  for (int m = 0; m < n_markers; ++m) state_[m] = MarkerState{};
  std::fill(estimated_.begin(), estimated_.end(), 0);
  runs_.assign(static_cast<size_t>(n_markers), Run{});
  std::fill(by_structure_.begin(), by_structure_.end(), 0);
  commit(frame, out);
  // Labels already in `out` next to the seed give the tracks their velocity,
  // so the first step of a fast limb is predicted like any other.
  for (Index other : {frame - dir, frame + dir}) {
    if (other < 0 || other >= take_.frames) continue;
    bool any = false;
    for (Index s = 0; s < take_.points; ++s) {
      const Index cell = other * take_.points + s;
      const int m = out.labels[cell];
      if (m < 0 || m >= n_markers || !take_.present(other, s) || state_[m].last_seen != frame) continue;
      const Eigen::Vector3d x = take_.at(other, s);
      state_[m].vel = other == frame - dir ? Eigen::Vector3d(state_[m].pos - x) : Eigen::Vector3d(x - state_[m].pos);
      state_[m].has_vel = true;
      any = true;
    }
    if (any) break;
  }
}

void Tracker::step(Index t, int dir, const SweepOutput& out) {
  t_ = t;
  gather_frame(take_, t, frame_);
  const Index n = frame_.size();
  std::fill(point_of_marker_.begin(), point_of_marker_.end(), -1);
  std::fill(conf_.begin(), conf_.end(), 0.0f);
  marker_of_point_.assign(static_cast<size_t>(n), -1);
  point_fragment_.assign(static_cast<size_t>(n), -1);
  if (fragments_)
    for (Index i = 0; i < n; ++i)
      point_fragment_[static_cast<size_t>(i)] = fragments_[t * take_.points + frame_.slots[static_cast<size_t>(i)]];

  point_link_.assign(static_cast<size_t>(n), -1);
  if (fragments_ && !prev_fragments_.empty())
    for (Index i = 0; i < n; ++i) point_link_[static_cast<size_t>(i)] = linked_marker(i);
  std::fill(tracked_.begin(), tracked_.end(), 0);
  std::fill(by_structure_.begin(), by_structure_.end(), 0);
  stage_predicted(t, dir);
  const auto& sets = body_.fit_sets();
  for (size_t f = 0; f < sets.size(); ++f) verify_segment(f, t, dir);
  for (size_t f = 0; f < sets.size(); ++f) {
    stage_rigid_fill(f);
    stage_structure(f);
  }
  maybe_reinitialise();
  commit(t, out);
}

void Tracker::stage_predicted(Index t, int dir) {
  edges_.clear();
  const int n_markers = body_.marker_count();
  std::vector<int> rows;
  for (int m = 0; m < n_markers; ++m) {
    const auto& s = state_[m];
    if (s.last_seen != t - dir) continue;
    predicted_[m] = s.has_vel ? Eigen::Vector3d(s.pos + s.vel) : s.pos;
    rows.push_back(m);
  }
  here_.clear();
  if (fragments_) {
    here_ = point_fragment_;
    std::sort(here_.begin(), here_.end());
  }
  for (int m : rows) {
    const auto& s = state_[m];
    const double gate = track_own_gate(s);
    const double g2 = gate * gate;
    // The marker's trajectory ended: it is more likely hidden than moved
    // onto another trajectory's point, so that costs four times more.
    const bool ended = fragments_ && s.fragment >= 0 && !std::binary_search(here_.begin(), here_.end(), s.fragment);
    for (Index i = 0; i < frame_.size(); ++i) {
      double d2 = (frame_.xyz.row(i).transpose() - predicted_[m]).squaredNorm() / g2;
      // A point continuing the fragment this marker had is likely the same
      // marker: its gate is doubled and its cost then quartered.
      if (point_link_[static_cast<size_t>(i)] == m) d2 *= 1.0 / 16.0;
      else if (ended) d2 *= 4.0;
      if (d2 < 1.0) edges_.push_back({m, static_cast<int>(i), d2});
    }
  }
  assign_components(rows, 0);
  for (int m : rows) tracked_[static_cast<size_t>(m)] = point_of_marker_[static_cast<size_t>(m)] >= 0;
}

double Tracker::track_own_gate(const MarkerState& s) const {
  // Each track's gate follows how well it has been predicted (a foot
  // striking the ground needs more than a sternum), up to the track_gate
  // bound but never below half the marker spacing: where markers sit far
  // apart for the body's height (a lower-body set), that floor is above the
  // bound, and the floor holds (std::clamp with its bounds the wrong way
  // round is undefined).
  const double floor_gate = 0.5 * body_.marker_spacing();
  return s.err2 < 0.0 ? track_gate_ : std::max(floor_gate, std::min(5.0 * std::sqrt(s.err2), track_gate_));
}

void Tracker::assign_components(const std::vector<int>& rows, int stage) {
  if (edges_.empty()) return;
  const int n_markers = body_.marker_count();
  const int n_points = static_cast<int>(frame_.size());
  const size_t nodes = static_cast<size_t>(n_markers + n_points);
  uf_.resize(nodes);
  for (size_t i = 0; i < nodes; ++i) uf_[i] = static_cast<int>(i);
  for (const auto& e : edges_) {
    const int ra = find_root(uf_, e.marker), rb = find_root(uf_, n_markers + e.point);
    if (ra != rb) uf_[ra] = rb;
  }
  const float stage_weight = stage == 0 ? 1.0f : 0.9f;
  // Bucket edges by component in one pass; most components are one marker
  // with one point and need no matrix at all.
  comp_of_root_.assign(nodes, -1);
  comp_edges_.clear();
  for (size_t e = 0; e < edges_.size(); ++e) {
    const int root = find_root(uf_, edges_[e].marker);
    int& c = comp_of_root_[static_cast<size_t>(root)];
    if (c < 0) {
      c = static_cast<int>(comp_edges_.size());
      comp_edges_.emplace_back();
    }
    comp_edges_[static_cast<size_t>(c)].push_back(static_cast<int>(e));
  }
  std::vector<int> comp_rows, comp_cols;
  for (const auto& list : comp_edges_) {
    if (list.size() == 1) {  // one marker, one point
      const Edge& e = edges_[static_cast<size_t>(list[0])];
      point_of_marker_[e.marker] = e.point;
      marker_of_point_[static_cast<size_t>(e.point)] = e.marker;
      conf_[e.marker] = stage_weight * match_confidence(e.cost);
      continue;
    }
    comp_rows.clear();
    comp_cols.clear();
    for (int ei : list) {
      const Edge& e = edges_[static_cast<size_t>(ei)];
      if (std::find(comp_rows.begin(), comp_rows.end(), e.marker) == comp_rows.end()) comp_rows.push_back(e.marker);
      if (std::find(comp_cols.begin(), comp_cols.end(), e.point) == comp_cols.end()) comp_cols.push_back(e.point);
    }
    Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(comp_rows.size()),
                                                     static_cast<Eigen::Index>(comp_cols.size()), 2.0);
    for (int ei : list) {
      const Edge& e = edges_[static_cast<size_t>(ei)];
      const auto ri = std::find(comp_rows.begin(), comp_rows.end(), e.marker) - comp_rows.begin();
      const auto ci = std::find(comp_cols.begin(), comp_cols.end(), e.point) - comp_cols.begin();
      cost(ri, ci) = e.cost;
    }
    const auto a = solve_assignment(cost, 1.0);
    const bool contested = comp_rows.size() > 1 || comp_cols.size() > 1;
    for (size_t i = 0; i < comp_rows.size(); ++i) {
      if (a[i] < 0) continue;
      const int m = comp_rows[i], p = comp_cols[static_cast<size_t>(a[i])];
      point_of_marker_[m] = p;
      marker_of_point_[static_cast<size_t>(p)] = m;
      // A contested match is less sure than an uncontested one.
      conf_[m] = stage_weight * (contested ? 0.9f : 1.0f) * match_confidence(cost(static_cast<Eigen::Index>(i), a[i]));
    }
  }
  (void)rows;
}

void Tracker::confirm_runs(Index t, const SweepOutput& out) {
  const Index need = params_.confirm_frames;
  for (size_t m = 0; m < runs_.size(); ++m) {
    Run& r = runs_[m];
    const int p = point_of_marker_[m];
    if (p >= 0) {
      if (r.length == 0) r.structural = by_structure_[m] != 0;  // a run starts
      ++r.length;
      if (r.structural && r.length <= need) r.cells.push_back(t * take_.points + frame_.slots[static_cast<size_t>(p)]);
      if (r.length >= need) r.cells.clear();  // confirmed
      continue;
    }
    // A run found from structure alone that ended within a few frames was
    // most likely a ghost in the right place: take its labels back.
    if (r.structural && r.length > 0 && r.length < need) {
      for (Index c : r.cells)
        if (out.labels[c] == static_cast<std::int32_t>(m)) out.labels[c] = -1, out.confidence[c] = 0.0f;
      // Of a marker that had no track yet (not shown so far, or never: a
      // marker the subject does not wear) it is no track either: where it
      // went must not make the next find "recent" (ghost after ghost, each
      // found beside the last one's heading, would never be asked to last).
      // A marker tracked before keeps what the run saw: in dense gaps its
      // short finds are mostly the marker itself.
      if (!r.before.ever) state_[m] = r.before;
    }
    r = Run{};
  }
}

void Tracker::maybe_reinitialise() {
  const int n_markers = body_.marker_count();
  // Count only labels carried by a track or a rigid fit: after a blackout,
  // finds from distances alone may be many and still be a body put together
  // wrongly.
  int labeled = 0;
  for (int m = 0; m < n_markers; ++m) labeled += (point_of_marker_[m] >= 0 && !by_structure_[m]) ? 1 : 0;
  const double want = params_.reinit_share * n_markers;
  if (labeled >= want) reinit_wait_ = 0, reinit_backoff_ = 1;
  if (labeled >= want || static_cast<double>(frame_.size()) < want) return;
  if (reinit_wait_ > 0) {
    --reinit_wait_;
    return;
  }
  ++reinit_tries_;
  const InitResult init = initialise_frame(templ_, frame_.xyz, up_, params_.fill_gate * templ_.height());
  if (init.assigned <= labeled || init.cost > 0.5) {
    reinit_wait_ = reinit_backoff_;
    reinit_backoff_ = std::min(2 * reinit_backoff_, kLongestReinitWait);
    return;
  }
  reinit_backoff_ = 1;
  ++reinits_;
  std::fill(marker_of_point_.begin(), marker_of_point_.end(), -1);
  for (int m = 0; m < n_markers; ++m) {
    point_of_marker_[m] = init.point_of_marker[m];
    conf_[m] = 0.0f;
    if (point_of_marker_[m] < 0) continue;
    marker_of_point_[static_cast<size_t>(point_of_marker_[m])] = m;
    conf_[m] = static_cast<float>(0.5 * (1.0 - init.cost));
    by_structure_[static_cast<size_t>(m)] = 1;
    state_[m].has_vel = false;
  }
}

void Tracker::impose_forced(Index t) {
  for (Index i = 0; i < frame_.size(); ++i) {
    const std::int32_t want = forced_[t * take_.points + frame_.slots[static_cast<size_t>(i)]];
    if (want == ForcedLabels::kFree) continue;
    const int had = marker_of_point_[static_cast<size_t>(i)];
    if (had >= 0 && had != want) point_of_marker_[had] = -1, conf_[had] = 0.0f;
    marker_of_point_[static_cast<size_t>(i)] = -1;
    if (want < 0) continue;
    const int other = point_of_marker_[want];
    if (other >= 0 && other != i) marker_of_point_[static_cast<size_t>(other)] = -1;
    // Not a prediction's find: its distance from the prediction says nothing
    // of the track's error, and no run check may take it back.
    if (other != i) tracked_[static_cast<size_t>(want)] = 0;
    point_of_marker_[want] = static_cast<int>(i);
    marker_of_point_[static_cast<size_t>(i)] = want;
    conf_[want] = 1.0f;
    by_structure_[static_cast<size_t>(want)] = 0;
  }
}

void Tracker::commit(Index t, const SweepOutput& out) {
  const int n_markers = body_.marker_count();
  if (forced_) impose_forced(t);
  for (int m = 0; m < n_markers; ++m) {
    auto& s = state_[m];
    const int p = point_of_marker_[m];
    if (p < 0) {
      // Hidden: the segment's prediction when there was one, else where it was last seen.
      if (!estimated_[m]) estimate_[m] = s.ever ? s.pos : Eigen::Vector3d::Constant(std::nan(""));
      continue;
    }
    const Eigen::Vector3d x = frame_.xyz.row(p).transpose();
    // The track as it was before this run: restored if the run is taken back.
    if (runs_[static_cast<size_t>(m)].length == 0) runs_[static_cast<size_t>(m)].before = s;
    if (tracked_[static_cast<size_t>(m)]) {
      const double e2 = (x - predicted_[static_cast<size_t>(m)]).squaredNorm();
      s.err2 = s.err2 < 0.0 ? e2 : 0.8 * s.err2 + 0.2 * e2;
    }
    s.fragment = point_fragment_[static_cast<size_t>(p)];
    const bool consecutive = s.ever && std::abs(s.last_seen - t) == 1;
    s.has_vel = consecutive;
    if (consecutive) s.vel = x - s.pos;
    s.pos = x;
    s.last_seen = t;
    s.ever = true;
    estimate_[m] = x;
  }
  // A marker seen again after a gap has no velocity of its own yet: lend it
  // the mean velocity of its segment's mates, so a fast foot is not lost.
  for (const auto& set : body_.fit_sets()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (int m : set.markers)
      if (state_[m].last_seen == t && state_[m].has_vel) sum += state_[m].vel, ++count;
    if (count == 0) continue;
    for (int i = 0; i < set.own; ++i) {
      auto& s = state_[set.markers[static_cast<size_t>(i)]];
      if (s.last_seen == t && !s.has_vel) s.vel = sum / count, s.has_vel = true;
    }
  }
  const Index row = t * take_.points;
  for (Index i = 0; i < frame_.size(); ++i) {
    const Index cell = row + frame_.slots[static_cast<size_t>(i)];
    const int m = marker_of_point_[static_cast<size_t>(i)];
    out.labels[cell] = m;
    out.confidence[cell] = m >= 0 ? conf_[m] : 0.0f;
  }
  confirm_runs(t, out);
  if (out.positions) {
    float* pos = out.positions + t * n_markers * 3;
    for (int m = 0; m < n_markers; ++m)
      for (int k = 0; k < 3; ++k) pos[m * 3 + k] = static_cast<float>(estimate_[m][k]);
  }
  prev_fragments_.clear();
  if (fragments_)
    for (Index i = 0; i < frame_.size(); ++i) {
      const int m = marker_of_point_[static_cast<size_t>(i)];
      if (m >= 0 && point_fragment_[static_cast<size_t>(i)] >= 0)
        prev_fragments_.push_back({point_fragment_[static_cast<size_t>(i)], m});
    }
  std::sort(prev_fragments_.begin(), prev_fragments_.end());
  std::fill(estimated_.begin(), estimated_.end(), 0);
}

}  // namespace mocaplabel::robust
