// The frame loop of the robust labeler: carries labels from one frame to the
// next (in either direction) in three stages per frame:
//   A. markers seen in the previous frame: constant-velocity prediction,
//      gated optimal assignment (components of the gating graph solved
//      separately, so the cost is near linear in the markers);
//   B. a hidden marker whose segment still shows three markers: predicted by
//      a rigid fit of the segment's reference shape, then gated assignment;
//   C. a hidden marker whose segment shows fewer: searched among the free
//      points by the segment's marker-to-marker distances (how a whole arm
//      is found again when it comes back somewhere else).
// When most markers are lost but the points are there, it re-initialises.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/robust/robust_params.hpp"
#include "robust/body_model.hpp"
#include "robust/frame_points.hpp"

namespace mocaplabel::robust {

// Where a sweep writes: rows of the take's (frames, points) arrays, and
// optionally (frames, markers, 3) estimated marker positions.
struct SweepOutput {
  std::int32_t* labels = nullptr;
  float* confidence = nullptr;
  float* positions = nullptr;  // may be null
};

class Tracker {
 public:
  // body: geometry used to track (possibly measured on the subject);
  // templ: the untouched template, for re-initialisation. fragments may be
  // null. All must outlive the tracker.
  Tracker(const BodyModel& body, const BodyModel& templ, const PointFrames& take, const std::int32_t* fragments,
          const RobustParams& params, const Eigen::Vector3d& up);

  // Starts from `frame` whose labels (per slot, -1 = none) and confidences
  // are already in `out`, to go on in direction dir; labels of the frames
  // next to it in `out`, if any, give the starting velocities.
  void seed(Index frame, int dir, const SweepOutput& out);
  // Labels frame t from the state left by frame t - dir (dir = +1 or -1).
  void step(Index t, int dir, const SweepOutput& out);
  // One sweep: forward from `from` to `to_fwd` and backward from `from` to
  // `to_bwd` (inclusive), starting from the labels already in `out` at
  // `from`; after_frame (if any) runs after each frame labeled.
  void sweep(Index from, Index to_fwd, Index to_bwd, const SweepOutput& out,
             const std::function<void()>& after_frame = nullptr);

  // With shapes measured on the subject, undo exchanged labels inside a
  // segment as soon as its shape shows them (off while the shapes are the
  // template's, which may be another subject's).
  void set_check_exchanges(bool on) { check_exchanges_ = on; }
  // (frames, points) labels the user's corrections force (ForcedLabels), or
  // null: each frame's assignment takes them before it becomes the tracks'
  // state, so the tracks follow a corrected marker on.
  void set_forced(const std::int32_t* forced) { forced_ = forced; }

  // Re-initialisations done so far, and tried (each try a whole-body search).
  int reinitialisations() const { return reinits_; }
  int reinitialisations_tried() const { return reinit_tries_; }

 private:
  struct MarkerState {
    Eigen::Vector3d pos = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel = Eigen::Vector3d::Zero();
    Index last_seen = -1;
    bool has_vel = false;
    bool ever = false;
    double err2 = -1.0;  // running mean squared prediction error (m^2), -1 = none yet
    std::int32_t fragment = -1;  // fragment of the point it had when last seen
  };

  void stage_predicted(Index t, int dir);
  // A track's gate around its constant-velocity prediction (m).
  double track_own_gate(const MarkerState& s) const;
  // Frees labels that do not fit their segment's shape (labels slid along
  // a segment while one of its markers was hidden).
  void verify_segment(size_t set_index, Index t, int dir);
  void undo_exchange(const FitSet& set, const std::vector<int>& rows, const std::vector<double>& res);
  void stage_rigid_fill(size_t set_index);
  void stage_structure(size_t set_index);
  void maybe_reinitialise();
  // Allowed error of a reference distance.
  double tolerance(const Neighbour& n) const;
  // Whether a point for `marker` keeps its distances to the labeled markers of its own segment.
  bool distances_agree(int marker, Index row) const;
  // Whether no labeled marker of `marker`'s own segment confirms its point
  // (every distance within its own segment unchecked or broken).
  bool unconfirmed(int marker) const;
  static bool own_marker(const FitSet& set, int marker);
  // Solves the gated matches in edges_ for `rows`, component by component.
  void assign_components(const std::vector<int>& rows, int stage);
  void commit(Index t, const SweepOutput& out);
  // Puts the forced labels of frame t into its assignment.
  void impose_forced(Index t);
  // Takes back the labels of runs found from structure alone that did not
  // last params.confirm_frames frames.
  void confirm_runs(Index t, const SweepOutput& out);
  int linked_marker(Index row) const;

  const BodyModel& body_;
  const BodyModel& templ_;
  const PointFrames& take_;
  const std::int32_t* fragments_;
  const RobustParams& params_;
  Eigen::Vector3d up_;
  double track_gate_, fill_gate_, length_tol_;

  std::vector<std::vector<size_t>> children_;  // per fit set: sets hanging from its markers
  std::vector<MarkerState> state_;
  FramePoints frame_;
  std::vector<int> point_of_marker_;  // row in frame_ or -1
  std::vector<int> marker_of_point_;  // marker or -1
  std::vector<float> conf_;  // per marker, this frame
  std::vector<Eigen::Vector3d> estimate_;  // per marker: where it is thought to be
  std::vector<char> estimated_;
  std::vector<double> fill_gate_of_;  // per marker: gate of this frame's rigid-fit prediction (if estimated_)
  std::vector<char> tracked_;
  std::vector<char> by_structure_;  // labeled this frame by structure search or re-initialisation
  struct Run {
    Index length = 0;
    bool structural = false;
    std::vector<Index> cells;  // cells labeled while unconfirmed
    MarkerState before;  // the marker's track before the run began
  };
  std::vector<Run> runs_;  // per marker: its current run of labeled frames  // matched by its own track (stage A) this
                           // frame            // estimate_ set by a prediction this frame
  std::vector<std::int32_t> point_fragment_;
  std::vector<int> point_link_;  // per point: marker its fragment had in the previous frame, or -1
  std::vector<std::pair<std::int32_t, int>> prev_fragments_;  // (fragment, marker), sorted
  // scratch of the gated assignment
  struct Edge {
    int marker;
    int point;
    double cost;  // normalised: 1 = gate
  };
  std::vector<Edge> edges_;
  std::vector<Eigen::Vector3d> predicted_;
  std::vector<int> uf_;
  std::vector<int> comp_of_root_;
  std::vector<std::vector<int>> comp_edges_;
  std::vector<std::int32_t> here_;  // fragments present this frame, sorted
  int reinits_ = 0, reinit_tries_ = 0;
  // A re-initialisation that found no better labels waits before the next
  // (reinit_wait_ frames left, doubling after each that fails): a body the
  // template cannot find in one frame is seldom found in the next, and each
  // try is a whole-body search.
  Index reinit_wait_ = 0, reinit_backoff_ = 1;
  Index t_ = 0;  // frame being labeled
  bool check_exchanges_ = false;
  const std::int32_t* forced_ = nullptr;
};

}  // namespace mocaplabel::robust
