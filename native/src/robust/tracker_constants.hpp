// Constants and helpers shared by the tracker's source files (private).
#pragma once

#include <cmath>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust::tracker_detail {

// An exchange of two labels is undone when it cuts the segment's shape
// residual to this share (far below what noise could do).
constexpr double kExchangeRatio = 0.15;

// A distance across a joint is steady where the take shows it spread under
// this share of the length tolerance (a foot cluster's marker to the
// shank's, an elbow marker to the wrist markers; a knee's to the hip's is
// not). The stretch checks count only such joint distances: at the whole
// tolerance the bench's rows were no better and the run's worse.
constexpr double kSteadyJointSpread = 0.5;

// How long a hidden marker's own track still says where it will reappear.
constexpr Index kRecentFrames = 10;

// The longest wait between two re-initialisations that find nothing better
// (Tracker::maybe_reinitialise): a lost body is looked for again at least
// this often, so a take where the template never fits costs a whole-body
// search every this many frames, not every frame.
constexpr Index kLongestReinitWait = 16;

// Confidence of a match at normalised cost d^2 / gate^2: a Gaussian whose
// sigma is a third of the gate.
inline float match_confidence(double cost) { return static_cast<float>(std::exp(-4.5 * cost)); }

}  // namespace mocaplabel::robust::tracker_detail
