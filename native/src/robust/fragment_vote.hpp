// Fragment voting: a fragment (one trajectory id over several frames) is one
// marker, so it takes the label most of its length carries, weighted by
// confidence. A second label with a real share of the fragment is taken as
// evidence of a swap and kept (unless the fragments were cut at swaps
// already); so is a label another fragment holds more firmly in that frame.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

// fragments: (frames x points) ids, -1 = none. labels/confidence are updated
// in place and stay one-to-one per frame. may_hold_swaps: false when the
// fragments were already cut where their points show a swap
// (fragment_cuts.hpp): each is then one marker, and a second label on it is
// the labeler's mistake, not a swap (13 bench draws of the run with gaps:
// a stretch of exchanged thigh or wrist labels kept as a "swap", 98.76 ->
// 99.86 % with one label per fragment; the swaps scenario stays at 100 %).
void vote_fragments(Index frames, Index points, int markers, const std::int32_t* fragments, std::int32_t* labels,
                    float* confidence, bool may_hold_swaps = true);

}  // namespace mocaplabel::robust
