// Tunables of the robust labeler. Distances are fractions of the template's
// height, so one set of defaults serves any subject size and unit-free
// geometry; none is fitted to a particular take.
#pragma once

namespace mocaplabel::robust {

struct RobustParams {
  // Keep the fitted marker positions (frames, markers, 3) in the result;
  // off by default to keep memory near the size of the take.
  bool keep_positions = false;
  // Gate of frame-to-frame tracking around the constant-velocity prediction,
  // as a fraction of body height (0.06 of 1.75 m = 10.5 cm: a running foot's
  // change of velocity between 60 Hz frames stays well inside it).
  double track_gate = 0.06;
  // Upper bound of the gate around a hidden marker's position predicted from
  // its segment's visible mates (rigid fit), as a fraction of body height;
  // the gate itself follows the fit (1.5 x length_tolerance, or 5 x the
  // worst residual of the visible mates).
  double fill_gate = 0.05;
  // Tolerance on a segment's marker-to-marker distances when a whole segment
  // is re-found from its structure, as a fraction of body height ...
  double length_tolerance = 0.012;
  // ... plus this fraction of the distance itself (soft tissue, joint play).
  double length_slack = 0.08;
  // A marker found again from segment distances alone (no track, no rigid
  // prediction) keeps those labels only if its track then lasts this many
  // frames; shorter runs are ghosts that happened to fit.
  int confirm_frames = 10;
  // Frames tried as starting points; the one whose template fit is best wins.
  int init_candidates = 6;
  // Re-initialise when fewer than this share of the markers keep a label
  // while the frame has at least as many points as markers times this share.
  double reinit_share = 0.5;
  // Second sweep over the take in the other direction, merged with the first.
  bool backward_pass = true;
  // Re-measure each segment's marker geometry on the subject from the first
  // sweep's confident frames before the second sweep (matters when the
  // template is another subject).
  bool refine_geometry = true;
  // Before measuring, give a marker left unlabeled (or whose labels do not
  // keep their distances to its mates) the free fragment that keeps them:
  // learns a one-marker limb of another build (needs fragments).
  bool rigid_fragments = true;
  // Undo exchanges of two markers of a segment that mirror it (the signs of
  // the tetrahedra it spans with the markers around it, from the template),
  // where the template's distances cannot decide (another subject).
  bool mirror_check = true;
  // Over each stretch where both are labeled, undo an exchange of two
  // one-marker segments' labels (elbow and wrist) that the distances to the
  // markers around them show (chain_check.hpp).
  bool chain_check = true;
  // The same stretch check for every two, and every three rotated, of a
  // segment's own markers (a pelvis's sacrum and ASIS, a shank's rear and
  // upper markers), which the take-level checks only undo when the whole
  // take is exchanged.
  bool pair_check = true;
  // The same for two of a segment's markers its own distances cannot tell
  // apart, by a marker of an adjacent segment whose distances to the two
  // differ the same way over the take (witness_check.hpp).
  bool witness_check = true;
  // Undo labels shifted along a segment onto its points and a free one
  // (label_shifts.hpp; needs fragments).
  bool shift_check = true;
  // Where the two sweeps label a segment differently in a frame, take the
  // sweep whose labels fit the segment's measured shape far better.
  bool shape_merge = true;
  // Give each fragment (trajectory id) the label most of its length carries,
  // after dropping the weaker of two claims to one label by fragments seen
  // in the same frame (drop_coexisting_claims).
  bool fragment_vote = true;
  // Cut a fragment where its points show it swapped with another (each one
  // continues where the other was heading), for the tracker and the vote.
  bool cut_swaps = true;
  // Labels with a confidence below this are dropped (-1).
  double min_confidence = 0.0;
};

}  // namespace mocaplabel::robust
