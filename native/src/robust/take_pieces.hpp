// Where a take loses the body: stretches in which most markers are gone (the
// subject out of the volume, the cameras blocked). Tracking cannot carry labels
// across such a stretch, so the take is cut there into pieces that each find
// the body from their own start, instead of re-initialising from one frame;
// and no sweep starts inside one (its labels there would be a guess).
#pragma once

#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

struct FrameRange {
  Index begin = 0;  // first frame
  Index end = 0;  // one past the last frame
};

// Per frame, 1 where it is lost: fewer points than `share` times the take's
// usual count (its median count, at most `markers`: ghosts do not raise the bar,
// markers the subject does not wear do not lower it below what the take shows).
std::vector<char> lost_frames(const PointFrames& take, int markers, double share);

// The pieces, in order, covering every frame once: a run of at least `min_run`
// lost frames with seen frames on both sides is cut in its middle; lost frames
// at either end of the take stay with their neighbouring piece.
std::vector<FrameRange> split_at_losses(const std::vector<char>& lost, Index min_run);

// The frames of `range` from its first to its last frame that is not lost
// (end one past that), or {-1, -1} when every frame is lost.
FrameRange seen_span(const std::vector<char>& lost, FrameRange range);

}  // namespace mocaplabel::robust
