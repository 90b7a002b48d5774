// Fragment voting: one trajectory id is one marker. A second label over a
// real share of it is kept as a swap only while the fragments may still
// hold swaps; once they were cut at swaps, the fragment takes one label.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "robust/fragment_vote.hpp"

namespace mocaplabel::robust {
namespace {

constexpr Index kFrames = 50, kPoints = 2;
constexpr int kMarkers = 2;

// Two fragments (slot = fragment = marker): slot 0 labeled 0 in frames
// 0-29 and 1 in 30-49 (an exchange the labeler made), slot 1 the other way.
struct Case {
  std::vector<std::int32_t> fragments, labels;
  std::vector<float> confidence;
};

Case exchanged_stretch() {
  Case c;
  for (Index f = 0; f < kFrames; ++f)
    for (Index s = 0; s < kPoints; ++s) {
      c.fragments.push_back(static_cast<std::int32_t>(s));
      c.labels.push_back(static_cast<std::int32_t>(f < 30 ? s : 1 - s));
      c.confidence.push_back(0.8f);
    }
  return c;
}

TEST(RobustFragmentVote, ASecondLabelIsKeptAsASwapWhileFragmentsMayHoldSwaps) {
  Case c = exchanged_stretch();
  const std::vector<std::int32_t> before = c.labels;
  vote_fragments(kFrames, kPoints, kMarkers, c.fragments.data(), c.labels.data(), c.confidence.data(), true);
  EXPECT_EQ(c.labels, before);
}

TEST(RobustFragmentVote, AFragmentCutAtSwapsTakesOneLabel) {
  Case c = exchanged_stretch();
  vote_fragments(kFrames, kPoints, kMarkers, c.fragments.data(), c.labels.data(), c.confidence.data(), false);
  for (Index f = 0; f < kFrames; ++f)
    for (Index s = 0; s < kPoints; ++s) EXPECT_EQ(c.labels[static_cast<size_t>(f * kPoints + s)], s) << f;
}

}  // namespace
}  // namespace mocaplabel::robust
