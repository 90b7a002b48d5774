// Swapped trajectories: a raw tracker that loses two markers where they pass
// close may hand each one's trajectory id over to the other. The points then
// say so themselves: from that frame on each trajectory continues where the
// other one was heading, not where it was itself. Such fragments are cut
// there, so the tracker's fragment prior and the fragment vote treat the two
// parts as the different markers they are.
#pragma once

#include <cstdint>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

// fragments: (frames x points) trajectory ids, -1 = none. Returns ids of the
// same shape where every fragment is cut at each frame at which it swapped
// with another: the pieces are numbered 0..n-1 (-1 stays -1, and so does an
// id on an empty slot).
std::vector<std::int32_t> cut_swapped_fragments(const PointFrames& take, const std::int32_t* fragments);

}  // namespace mocaplabel::robust
