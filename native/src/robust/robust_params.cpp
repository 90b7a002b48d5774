#include "mocaplabel/robust/robust_params.hpp"

namespace mocaplabel::robust {

const std::vector<ParamInfo<RobustParams>>& robust_param_table() {
  using P = RobustParams;
  static const std::vector<ParamInfo<P>> table = {
      // Off by default to keep memory near the size of the take.
      {"keep_positions", &P::keep_positions, 0, 0, false, false,
       "keep the fitted marker positions (frames, markers, 3) in the result"},
      // 0.06 of 1.75 m = 10.5 cm: a running foot's change of velocity between
      // 60 Hz frames stays well inside it.
      {"track_gate", &P::track_gate, 0, 1, true, true,
       "gate of frame-to-frame tracking around the constant-velocity prediction, a fraction of body height"},
      // The gate itself follows the fit (1.5 x length_tolerance, or 5 x the worst
      // residual of the visible mates); this bounds it. Also the residual scale of the start.
      {"fill_gate", &P::fill_gate, 0, 1, true, true,
       "upper bound of the gate around a hidden marker predicted from its segment's visible mates, "
       "a fraction of body height"},
      {"length_tolerance", &P::length_tolerance, 0, 1, true, true,
       "tolerance on a segment's marker-to-marker distances when it is re-found from its structure, "
       "a fraction of body height ..."},
      // Soft tissue and joint play; three times this across a joint.
      {"length_slack", &P::length_slack, 0, 1, false, true, "... plus this share of the distance itself"},
      // Shorter runs are ghosts that happened to fit.
      {"confirm_frames", &P::confirm_frames, 0, 100000, false, false,
       "frames a marker re-found from segment distances alone must then be tracked to keep its labels"},
      {"init_candidates", &P::init_candidates, 1, 1000, false, false,
       "frames tried as starting points, one per equal window of the take (the fullest frame of each)"},
      // Each judged start costs a 61-frame track.
      {"judged_starts", &P::judged_starts, 1, 1000, false, false,
       "of those, the cheapest template fits tracked 30 frames either way; the one whose labels fit the body "
       "best over them starts the take (1: the cheapest fit in its own frame)"},
      {"reinit_share", &P::reinit_share, 0, 1, true, false,
       "re-initialise when fewer than this share of the markers keep a label while the frame has as many points"},
      {"backward_pass", &P::backward_pass, 0, 0, false, false,
       "a second sweep over the take in the other direction, merged with the first"},
      // Matters when the template is another subject.
      {"refine_geometry", &P::refine_geometry, 0, 0, false, false,
       "measure each segment's marker geometry on the subject from the first sweep's confident frames"},
      // Learns a one-marker limb of another build.
      {"rigid_fragments", &P::rigid_fragments, 0, 0, false, false,
       "give a marker left unlabeled, or whose labels break its distances, the free fragment that keeps them "
       "(needs fragments)"},
      // Where the template's distances cannot decide (another subject).
      {"mirror_check", &P::mirror_check, 0, 0, false, false,
       "undo exchanges of two markers of a segment that mirror it, by the signs of the tetrahedra of the template"},
      {"chain_check", &P::chain_check, 0, 0, false, false,
       "per stretch, undo an exchange of two one-marker segments' labels (elbow and wrist) the distances show"},
      // The take-level checks only undo these when the whole take is exchanged.
      {"pair_check", &P::pair_check, 0, 0, false, false,
       "the same for every two, and every three rotated, of a segment's own markers"},
      {"witness_check", &P::witness_check, 0, 0, false, false,
       "the same for two markers a segment's own distances cannot tell apart, by an adjacent segment's marker"},
      {"shift_check", &P::shift_check, 0, 0, false, false,
       "undo labels shifted along a segment onto its points and a free one (needs fragments)"},
      {"shape_merge", &P::shape_merge, 0, 0, false, false,
       "where the two sweeps label a segment differently, take the one whose labels fit its shape far better"},
      {"fragment_vote", &P::fragment_vote, 0, 0, false, false,
       "give each fragment the label most of its length carries, after dropping the weaker of coexisting claims"},
      {"cut_swaps", &P::cut_swaps, 0, 0, false, false,
       "cut a fragment where its points show it swapped with another, for the tracker and the vote"},
      {"min_confidence", &P::min_confidence, 0, 1, false, false, "labels with a confidence below this are dropped"},
      // Off by default: one byte per point and a copy of the labels while a stage runs.
      {"trace_stages", &P::trace_stages, 0, 0, false, false,
       "record which stage last changed each label (Labeling.changed_by, Labeling.stage_names)"},
  };
  return table;
}

}  // namespace mocaplabel::robust
