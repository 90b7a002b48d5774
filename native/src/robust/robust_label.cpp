#include "mocaplabel/robust/robust_label.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "mocaplabel/core/errors.hpp"
#include "piece_state.hpp"
#include "robust/body_model.hpp"
#include "robust/chain_check.hpp"
#include "robust/chirality_check.hpp"
#include "robust/fragment_cuts.hpp"
#include "robust/fragment_overlap.hpp"
#include "robust/fragment_vote.hpp"
#include "robust/frame_points.hpp"
#include "robust/initialisation.hpp"
#include "robust/label_shifts.hpp"
#include "robust/rigid_fragments.hpp"
#include "robust/seed_check.hpp"
#include "robust/shape_merge.hpp"
#include "robust/subject_geometry.hpp"
#include "robust/sweep_merge.hpp"
#include "robust/take_pieces.hpp"
#include "robust/tracker.hpp"
#include "robust/witness_check.hpp"
#include "stage_trace.hpp"
#include "start.hpp"

namespace mocaplabel::robust {
namespace {

// Labels of the first sweep trusted for measuring the subject.
constexpr float kGeometryConfidence = 0.5f;
// A fragment adopted for its distances counts as a confident label (so its
// lengths are measured), below a clean track's.
constexpr float kRigidConfidence = 0.6f;
// Fewest sampled frames a fragment must share with a mate to be adopted.
constexpr Index kRigidMinFrames = 20;
// Lost frames in a row that cut the take (take_pieces): a frame or two with
// most markers gone is bridged by the tracker; longer, every piece starts anew.
constexpr Index kMinLostRun = 3;

// A sweep of the piece that reports its frames as progress.
void sweep(Tracker& tracker, Index from, Index to_fwd, Index to_bwd, const SweepOutput& out, PieceState& s) {
  tracker.sweep(from, to_fwd, to_bwd, out, [&] { s.progress.update(++s.done); });
}

RigidFragmentOptions rigid_options(PieceState& s) {
  RigidFragmentOptions rigid;
  rigid.poll = [&progress = s.progress] { progress.poll(); };
  rigid.tolerance = s.tolerance();
  rigid.min_frames = std::max<Index>(kRigidMinFrames, 2 * s.params.confirm_frames);
  rigid.confidence = kRigidConfidence;
  return rigid;
}

// ---- The stages of one piece, in the order they run (kPieceStages). ----

void find_start(PieceState& s) {
  s.start = choose_start(s.templ, s.take, s.fragments, s.params, s.up, s.init_gate());
  ++s.done;
  if (!s.found()) return;  // no frame with three points: nothing to label
  s.body.scale_shapes(s.start.init.scale);
  s.calibrated = s.body;
  write_start(s.start, s.take, s.init_gate(), s.labels, s.confidence);
}

void first_sweep(PieceState& s) {
  Tracker tracker(s.body, s.templ, s.take, s.fragments, s.params, s.up);
  tracker.set_forced(s.forced);
  sweep(tracker, s.start.frame, s.take.frames - 1, 0, SweepOutput{s.labels, s.confidence, s.positions}, s);
}

void chirality(PieceState& s) { exchange_by_chirality(s.body, s.take, s.labels); }

void adopt_fragments(PieceState& s, const BodyModel& body) {
  if (s.fragments) adopt_rigid_fragments(body, s.take, s.fragments, rigid_options(s), s.labels, s.confidence);
}
void rigid_fragments_first(PieceState& s) {
  if (s.two_sweeps()) adopt_fragments(s, s.body);
}

void measure_subject(PieceState& s) {
  if (!s.two_sweeps()) return;
  const auto own_spread =
      measure_subject_geometry(s.body, s.take, s.labels, s.confidence, kGeometryConfidence, s.forced);
  calibrate_rigid_lengths(s.calibrated, s.body, own_spread, s.tolerance());
}

void second_sweep(PieceState& s) {
  if (!s.two_sweeps()) return;
  const size_t cells = static_cast<size_t>(s.take.frames * s.take.points);
  s.labels2.assign(s.labels, s.labels + cells);
  s.confidence2.assign(s.confidence, s.confidence + cells);
  SweepOutput second{s.labels2.data(), s.confidence2.data(), nullptr};
  Tracker tracker(s.body, s.templ, s.take, s.fragments, s.params, s.up);
  tracker.set_check_exchanges(s.params.refine_geometry);
  tracker.set_forced(s.forced);
  // Each frame is now reached from the other side: frames after the start
  // from the last seen frame back, frames before it from the first seen one
  // on. Not from a lost frame at the piece's end: the few labels the first
  // sweep kept there would seed the whole second sweep with a guess.
  const Index last = s.seen.begin < 0 ? s.take.frames - 1 : s.seen.end - 1;
  const Index first_seen = s.seen.begin < 0 ? 0 : s.seen.begin;
  for (Index f : {first_seen, last})
    if (f != s.start.frame)
      drop_doubtful_seed_labels(s.templ, s.take, f, s.up, s.init_gate(), s.labels2.data(), s.confidence2.data());
  if (s.start.frame < last) sweep(tracker, last, last, s.start.frame + 1, second, s);
  if (s.start.frame > first_seen) sweep(tracker, first_seen, s.start.frame - 1, first_seen, second, s);
}

void shape_merge(PieceState& s) {
  // Residuals below a tenth of the length tolerance per marker are noise.
  if (s.two_sweeps())
    prefer_sweep_by_shape(s.body, s.take, s.labels, s.confidence, s.labels2.data(), s.confidence2.data(),
                          0.1 * s.tolerance());
}

void merge(PieceState& s) {
  if (!s.two_sweeps()) return;
  merge_sweeps(s.take.frames, s.take.points, s.templ.marker_count(), s.labels, s.confidence, s.labels2.data(),
               s.confidence2.data());
  s.labels2 = {}, s.confidence2 = {};
}

void mirrored_frames(PieceState& s) { exchange_mirrored_frames(s.body, s.take, s.labels); }
void chain(PieceState& s) {
  exchange_chain_stretches(s.calibrated, s.take, s.fragments, s.labels, s.tolerance(), s.params.length_slack);
}
void pairs(PieceState& s) {
  exchange_set_stretches(s.calibrated, s.take, s.fragments, s.labels, s.tolerance(), s.params.length_slack, &s.body);
}
void shifts(PieceState& s) {
  undo_label_shifts(s.calibrated, s.take, s.fragments, s.labels, s.confidence, s.tolerance(), s.params.length_slack);
}
// Once more on the final labels: a marker whose label sat on another
// marker's point over the take (the bicep's point labeled elbow, the
// elbow's own point free) takes the free fragment that keeps its distances.
void rigid_fragments_last(PieceState& s) {
  if (s.params.backward_pass) adopt_fragments(s, s.calibrated);
}

struct PieceStage {
  const char* name;
  bool RobustParams::* enabled;  // null: always runs
  void (*run)(PieceState&);
};

const PieceStage kPieceStages[] = {
    {"start", nullptr, find_start},
    {"first_sweep", nullptr, first_sweep},
    {"chirality_check", &RobustParams::mirror_check, chirality},
    {"rigid_fragments", &RobustParams::rigid_fragments, rigid_fragments_first},
    {"measure_subject", &RobustParams::refine_geometry, measure_subject},
    {"second_sweep", &RobustParams::backward_pass, second_sweep},
    {"shape_merge", &RobustParams::shape_merge, shape_merge},
    {"merge_sweeps", nullptr, merge},
    {"mirrored_frames", &RobustParams::mirror_check, mirrored_frames},
    {"chain_check", &RobustParams::chain_check, chain},
    {"pair_check", &RobustParams::pair_check, pairs},
    {"shift_check", &RobustParams::shift_check, shifts},
    {"rigid_fragments_last", &RobustParams::rigid_fragments, rigid_fragments_last},
};

// After every stage: what the user corrected stays corrected (a stage that
// exchanges two labels over a stretch may have reached a corrected frame).
void keep_corrections(const std::int32_t* forced, Index frames, Index points, std::int32_t* labels, float* confidence,
                      StageTrace& trace, size_t first_cell) {
  if (forced)
    trace.run("corrections", labels, first_cell, static_cast<size_t>(frames * points),
              [&] { impose_forced(forced, frames, points, labels, confidence); });
}

bool is_sweep(const PieceStage& stage) { return stage.run == first_sweep || stage.run == second_sweep; }

// Progress: the sweeps count a unit per frame; the other stages share one
// more unit per frame of the piece, each stage's share counted as it ends
// (or is skipped).
void label_piece(PieceState& s, StageTrace& trace, size_t first_cell) {
  const size_t cells = static_cast<size_t>(s.take.frames * s.take.points);
  const Index others = static_cast<Index>(std::count_if(std::begin(kPieceStages), std::end(kPieceStages),
                                                        [](const PieceStage& p) { return !is_sweep(p); }));
  Index ended = 0;
  const auto count_stage = [&] {
    ++ended;
    s.done += s.take.frames * ended / others - s.take.frames * (ended - 1) / others;
    s.progress.update(s.done);
  };
  for (const PieceStage& stage : kPieceStages) {
    const bool runs = (!stage.enabled || s.params.*stage.enabled) && (stage.run == find_start || s.found());
    if (runs) {
      trace.run(stage.name, s.labels, first_cell, cells, [&] { stage.run(s); });
      keep_corrections(s.forced, s.take.frames, s.take.points, s.labels, s.confidence, trace, first_cell);
    }
    if (!is_sweep(stage)) count_stage();
  }
}

}  // namespace

void validate(const RobustParams& p) { validate_params(p, robust_param_table(), "RobustParams"); }

Labeling robust_label(const SkeletonModel& model, const PointFrames& take, const std::int32_t* fragments,
                      const RobustParams& params, int up_axis, const ProgressFn& progress_fn,
                      const std::vector<Correction>& corrections) {
  validate(params);
  if (up_axis < 0 || up_axis > 2) throw InvalidArgument("up_axis must be 0 (X), 1 (Y) or 2 (Z)");
  require_points(take);
  const int n_markers = model.marker_count();
  Labeling out;
  out.frames = take.frames;
  out.points = take.points;
  out.markers = n_markers;
  const size_t cells = static_cast<size_t>(take.frames * take.points);
  out.labels.assign(cells, -1);
  out.confidence.assign(cells, 0.0f);
  out.iterations.assign(static_cast<size_t>(take.frames), 0);
  if (params.keep_positions) out.positions.assign(static_cast<size_t>(take.frames * n_markers * 3), std::nanf(""));

  // The sweeps' frames, and as many units for the other stages (label_piece).
  const Index passes = params.backward_pass ? 3 : 2;
  ProgressReporter progress(progress_fn, take.frames * passes);
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  up[up_axis] = 1.0;
  StageTrace trace(params.trace_stages, cells);
  std::int32_t* labels = out.labels.data();
  float* confidence = out.confidence.data();

  const BodyModel templ(model);
  progress.update(0);
  // Trajectories the raw tracker swapped are cut where they swapped: each
  // part is one marker, for the tracker's fragment prior and for the vote.
  std::vector<std::int32_t> cut_ids;
  if (fragments && params.cut_swaps) {
    cut_ids = cut_swapped_fragments(take, fragments);
    fragments = cut_ids.data();
  }
  // Along the trajectories as cut: a correction made after the raw tracker
  // swapped two markers holds for the part it was made on.
  const ForcedLabels forced(take, fragments, corrections, n_markers);
  Index done = 0;
  const std::vector<char> lost = lost_frames(take, n_markers, params.reinit_share);
  for (const FrameRange& piece : split_at_losses(lost, kMinLostRun)) {
    const Index offset = piece.begin * take.points;
    const PointFrames part{take.point(piece.begin, 0), piece.end - piece.begin, take.points};
    FrameRange seen = seen_span(lost, piece);
    if (seen.begin >= 0) seen = {seen.begin - piece.begin, seen.end - piece.begin};
    PieceState state(templ, part, fragments ? fragments + offset : nullptr, seen, params, up, labels + offset,
                     confidence + offset,
                     params.keep_positions ? out.positions.data() + piece.begin * n_markers * 3 : nullptr,
                     forced.empty() ? nullptr : forced.data() + offset, progress, done);
    label_piece(state, trace, static_cast<size_t>(offset));
  }
  // Over the whole take: a fragment tracked through a lost stretch votes
  // across the pieces. Coexisting claims go first, so that a marker's own
  // trajectory, freed of a ghost that claimed the label beside it, takes the
  // label on its whole length.
  if (params.fragment_vote && fragments) {
    trace.run("coexisting_claims", labels, 0, cells,
              [&] { drop_coexisting_claims(take, fragments, labels, confidence); });
    trace.run("fragment_vote", labels, 0, cells, [&] {
      vote_fragments(take.frames, take.points, n_markers, fragments, labels, confidence, !params.cut_swaps);
    });
  }
  // On the voted labels, one per fragment: before the vote a pair's labels
  // can still alternate frame by frame where the sweeps differed, and a
  // witness's sign with them.
  if (params.witness_check)
    trace.run("witness_check", labels, 0, cells, [&] {
      exchange_witnessed_stretches(templ, take, fragments, labels, params.length_tolerance * templ.height());
    });

  keep_corrections(forced.data(), take.frames, take.points, labels, confidence, trace, 0);
  trace.run("min_confidence", labels, 0, cells, [&] {
    for (size_t c = 0; c < cells; ++c)
      if (labels[c] >= 0 && confidence[c] < params.min_confidence) labels[c] = -1, confidence[c] = 0.0f;
  });
  if (params.keep_positions)
    for (Index f = 0; f < take.frames; ++f)
      for (Index s = 0; s < take.points; ++s) {
        const std::int32_t m = out.labels[static_cast<size_t>(take.cell(f, s))];
        if (m < 0) continue;
        const float* p = take.point(f, s);
        std::copy(p, p + 3, out.positions.begin() + (f * n_markers + m) * 3);
      }
  if (params.trace_stages) {
    out.stage_names = trace.names();
    out.changed_by = std::move(trace.changed_by());
  }
  progress.update(take.frames * passes);
  return out;
}

}  // namespace mocaplabel::robust
