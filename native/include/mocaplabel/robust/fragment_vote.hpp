// Fragment voting: a fragment (one trajectory id over several frames) is one
// marker, so it takes the label most of its length carries, weighted by
// confidence. A second label with a real share of the fragment is taken as
// evidence of a swap and kept; so is a label another fragment holds more
// firmly in that frame.
#pragma once

#include <cstdint>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

// fragments: (frames x points) ids, -1 = none. labels/confidence are updated
// in place and stay one-to-one per frame.
void vote_fragments(Index frames, Index points, int markers, const std::int32_t* fragments, std::int32_t* labels,
                    float* confidence);

}  // namespace mocaplabel::robust
