#include "mocaplabel/robust/robust_label.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/robust/body_model.hpp"
#include "mocaplabel/robust/chain_check.hpp"
#include "mocaplabel/robust/chirality_check.hpp"
#include "mocaplabel/robust/fragment_cuts.hpp"
#include "mocaplabel/robust/fragment_overlap.hpp"
#include "mocaplabel/robust/fragment_vote.hpp"
#include "mocaplabel/robust/frame_points.hpp"
#include "mocaplabel/robust/initialisation.hpp"
#include "mocaplabel/robust/label_shifts.hpp"
#include "mocaplabel/robust/rigid_fragments.hpp"
#include "mocaplabel/robust/seed_check.hpp"
#include "mocaplabel/robust/shape_merge.hpp"
#include "mocaplabel/robust/subject_geometry.hpp"
#include "mocaplabel/robust/swap_check.hpp"
#include "mocaplabel/robust/sweep_merge.hpp"
#include "mocaplabel/robust/take_pieces.hpp"
#include "mocaplabel/robust/tracker.hpp"
#include "mocaplabel/robust/witness_check.hpp"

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

struct Start {
  Index frame = -1;
  InitResult init;
};

// The init candidates: in each of n equal windows of the take, the frame
// with the most points; the candidate whose template fit is cheapest wins.
Start choose_start(const BodyModel& templ, const PointFrames& take, const Eigen::Vector3d& up, double gate, int n) {
  Start best;
  FramePoints fp;
  const Index windows = std::max<Index>(1, std::min<Index>(n, take.frames));
  for (Index w = 0; w < windows; ++w) {
    const Index lo = take.frames * w / windows, hi = take.frames * (w + 1) / windows;
    Index pick = -1, most = -1;
    for (Index f = lo; f < hi; ++f) {
      Index count = 0;
      for (Index s = 0; s < take.points; ++s) count += take.present(f, s) ? 1 : 0;
      if (count > most) most = count, pick = f;
    }
    if (pick < 0 || most < 3) continue;
    gather_frame(take, pick, fp);
    InitResult r = initialise_frame(templ, fp.xyz, up, gate);
    const bool better = best.frame < 0 || r.cost < best.init.cost;
    if (better) best = Start{pick, std::move(r)};
  }
  return best;
}

void write_start(const Start& start, const PointFrames& take, double gate, std::int32_t* labels, float* conf) {
  FramePoints fp;
  gather_frame(take, start.frame, fp);
  const auto& a = start.init.point_of_marker;
  const double g2 = gate * gate * start.init.scale * start.init.scale;
  for (size_t m = 0; m < a.size(); ++m) {
    if (a[m] < 0) continue;
    const Index cell = take.cell(start.frame, fp.slots[static_cast<size_t>(a[m])]);
    const double d2 = (fp.xyz.row(a[m]) - start.init.fitted.row(static_cast<Eigen::Index>(m))).squaredNorm();
    labels[cell] = static_cast<std::int32_t>(m);
    conf[cell] = static_cast<float>(std::exp(-4.5 * d2 / g2));
  }
}

// One sweep: forward from `from` to `to_fwd` and backward from `from` to `to_bwd`
// (inclusive), starting from the labels already in `out` at `from`.
void sweep(Tracker& tracker, Index from, Index to_fwd, Index to_bwd, const SweepOutput& out, ProgressReporter& progress,
           Index& done) {
  tracker.seed(from, +1, out);
  for (Index t = from + 1; t <= to_fwd; ++t) {
    tracker.step(t, +1, out);
    progress.update(++done);
  }
  tracker.seed(from, -1, out);
  for (Index t = from - 1; t >= to_bwd; --t) {
    tracker.step(t, -1, out);
    progress.update(++done);
  }
}

RigidFragmentOptions rigid_options(const RobustParams& params, const BodyModel& body) {
  RigidFragmentOptions rigid;
  rigid.tolerance = params.length_tolerance * body.height();
  rigid.min_frames = std::max<Index>(kRigidMinFrames, 2 * params.confirm_frames);
  rigid.confidence = kRigidConfidence;
  return rigid;
}

// One piece of the take (see take_pieces): its own start, the first sweep
// both ways, the take-level exchange checks, the subject's geometry and the
// second sweep, merged into labels/conf (the piece's rows of the take's arrays).
// `seen`: the piece's frames from its first to its last one that is not lost
// (piece frame numbers, see seen_span).
void label_piece(const BodyModel& templ, const PointFrames& take, const std::int32_t* fragments, FrameRange seen,
                 const RobustParams& params, const Eigen::Vector3d& up, int n_markers, std::int32_t* labels,
                 float* conf, float* positions, ProgressReporter& progress, Index& done) {
  const double init_gate = params.fill_gate * templ.height();
  const Start start = choose_start(templ, take, up, init_gate, params.init_candidates);
  ++done;
  if (start.frame < 0) return;  // no frame with three points: nothing to label

  BodyModel body = templ;
  body.scale_shapes(start.init.scale);
  // The template at the subject's size, before any measuring: the stretch
  // checks' lengths must not come from labels they may find exchanged.
  const BodyModel scaled = body;
  SweepOutput first{labels, conf, positions};
  write_start(start, take, init_gate, first.labels, first.confidence);
  {
    Tracker tracker(body, templ, take, fragments, params, up);
    sweep(tracker, start.frame, take.frames - 1, 0, first, progress, done);
  }
  exchange_mirrored_labels(body, take, first.labels);
  exchange_by_handedness(body, take, first.labels);
  exchange_by_neighbours(body, take, first.labels, params.length_tolerance * body.height(), params.length_slack);
  if (params.mirror_check) exchange_by_chirality(body, take, first.labels);

  if (params.backward_pass && take.frames > 1) {
    if (params.rigid_fragments && fragments)
      adopt_rigid_fragments(body, take, fragments, rigid_options(params, body), first.labels, first.confidence);
    if (params.refine_geometry)
      measure_subject_geometry(body, take, first.labels, first.confidence, kGeometryConfidence);
    const size_t cells = static_cast<size_t>(take.frames * take.points);
    std::vector<std::int32_t> labels2(labels, labels + cells);
    std::vector<float> conf2(conf, conf + cells);
    SweepOutput second{labels2.data(), conf2.data(), nullptr};
    Tracker tracker(body, templ, take, fragments, params, up);
    tracker.set_check_exchanges(params.refine_geometry);
    // Each frame is now reached from the other side: frames after the start
    // from the last seen frame back, frames before it from the first seen one
    // on. Not from a lost frame at the piece's end: the few labels the first
    // sweep kept there would seed the whole second sweep with a guess.
    const Index last = seen.begin < 0 ? take.frames - 1 : seen.end - 1;
    const Index first_seen = seen.begin < 0 ? 0 : seen.begin;
    for (Index f : {first_seen, last})
      if (f != start.frame) drop_doubtful_seed_labels(templ, take, f, up, init_gate, labels2.data(), conf2.data());
    if (start.frame < last) sweep(tracker, last, last, start.frame + 1, second, progress, done);
    if (start.frame > first_seen) sweep(tracker, first_seen, start.frame - 1, first_seen, second, progress, done);
    // Residuals below a tenth of the length tolerance per marker are noise.
    if (params.shape_merge)
      prefer_sweep_by_shape(body, take, labels, conf, labels2.data(), conf2.data(),
                            0.1 * params.length_tolerance * body.height());
    merge_sweeps(take.frames, take.points, n_markers, labels, conf, labels2.data(), conf2.data());
  }
  if (params.mirror_check) exchange_mirrored_frames(body, take, labels);
  const double tolerance = params.length_tolerance * body.height();
  if (params.chain_check) exchange_chain_stretches(scaled, take, fragments, labels, tolerance, params.length_slack);
  if (params.pair_check) exchange_set_stretches(scaled, take, fragments, labels, tolerance, params.length_slack, &body);
  if (params.shift_check) undo_label_shifts(scaled, take, fragments, labels, conf, tolerance, params.length_slack);
  // Once more on the final labels: a marker whose label sat on another
  // marker's point over the take (the bicep's point labeled elbow, the
  // elbow's own point free) takes the free fragment that keeps its distances.
  if (params.backward_pass && params.rigid_fragments && fragments)
    adopt_rigid_fragments(scaled, take, fragments, rigid_options(params, body), labels, conf);
}

}  // namespace

void validate(const RobustParams& p) { validate_params(p, robust_param_table(), "RobustParams"); }

Labeling robust_label(const SkeletonModel& model, const PointFrames& take, const std::int32_t* fragments,
                      const RobustParams& params, int up_axis, const ProgressFn& progress_fn) {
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

  const Index passes = params.backward_pass ? 2 : 1;
  ProgressReporter progress(progress_fn, take.frames * passes);
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  up[up_axis] = 1.0;

  const BodyModel templ(model);
  progress.update(0);
  // Trajectories the raw tracker swapped are cut where they swapped: each
  // part is one marker, for the tracker's fragment prior and for the vote.
  std::vector<std::int32_t> cut_ids;
  if (fragments && params.cut_swaps) {
    cut_ids = cut_swapped_fragments(take, fragments);
    fragments = cut_ids.data();
  }
  Index done = 0;
  const std::vector<char> lost = lost_frames(take, n_markers, params.reinit_share);
  for (const FrameRange& piece : split_at_losses(lost, kMinLostRun)) {
    const Index offset = piece.begin * take.points;
    const PointFrames part{take.point(piece.begin, 0), piece.end - piece.begin, take.points};
    FrameRange seen = seen_span(lost, piece);
    if (seen.begin >= 0) seen = {seen.begin - piece.begin, seen.end - piece.begin};
    label_piece(templ, part, fragments ? fragments + offset : nullptr, seen, params, up, n_markers,
                out.labels.data() + offset, out.confidence.data() + offset,
                params.keep_positions ? out.positions.data() + piece.begin * n_markers * 3 : nullptr, progress, done);
  }
  // Over the whole take: a fragment tracked through a lost stretch votes
  // across the pieces. Coexisting claims go first, so that a marker's own
  // trajectory, freed of a ghost that claimed the label beside it, takes the
  // label on its whole length.
  if (params.fragment_vote && fragments) {
    drop_coexisting_claims(take, fragments, out.labels.data(), out.confidence.data());
    vote_fragments(take.frames, take.points, n_markers, fragments, out.labels.data(), out.confidence.data(),
                   !params.cut_swaps);
  }
  // On the voted labels, one per fragment: before the vote a pair's labels
  // can still alternate frame by frame where the sweeps differed, and a
  // witness's sign with them.
  if (params.witness_check)
    exchange_witnessed_stretches(templ, take, fragments, out.labels.data(), params.length_tolerance * templ.height());

  for (size_t c = 0; c < cells; ++c)
    if (out.labels[c] >= 0 && out.confidence[c] < params.min_confidence) out.labels[c] = -1, out.confidence[c] = 0.0f;
  if (params.keep_positions)
    for (Index f = 0; f < take.frames; ++f)
      for (Index s = 0; s < take.points; ++s) {
        const std::int32_t m = out.labels[static_cast<size_t>(take.cell(f, s))];
        if (m < 0) continue;
        const float* p = take.point(f, s);
        std::copy(p, p + 3, out.positions.begin() + (f * n_markers + m) * 3);
      }
  progress.update(take.frames * passes);
  return out;
}

}  // namespace mocaplabel::robust
