// Lost frames and the pieces a take is cut into at them.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "robust/take_pieces.hpp"

namespace mocaplabel::robust {
namespace {

// A take of `frames` frames, `slots` slots, with counts[f] points in frame f.
std::vector<float> take_with(const std::vector<int>& counts, Index slots) {
  std::vector<float> xyz(counts.size() * static_cast<size_t>(slots) * 3, std::nanf(""));
  for (size_t f = 0; f < counts.size(); ++f)
    for (int s = 0; s < counts[f]; ++s)
      for (int k = 0; k < 3; ++k)
        xyz[(f * static_cast<size_t>(slots) + static_cast<size_t>(s)) * 3 + static_cast<size_t>(k)] =
            0.1f * static_cast<float>(s + k);
  return xyz;
}

TEST(TakePieces, LostIsBelowAShareOfTheUsualCountNotOfTheGhosts) {
  // 10 markers; the take usually shows 12 points (two ghosts): the bar is half of 10, not of 12.
  const std::vector<int> counts{12, 12, 5, 4, 12, 12, 0};
  const std::vector<float> xyz = take_with(counts, 12);
  const PointFrames take{xyz.data(), static_cast<Index>(counts.size()), 12};
  EXPECT_EQ(lost_frames(take, 10, 0.5), (std::vector<char>{0, 0, 0, 1, 0, 0, 1}));
  // markers the subject does not wear: a take that shows 6 of 20 is not lost everywhere
  const std::vector<int> few{6, 6, 6, 2, 6};
  const std::vector<float> xyz2 = take_with(few, 6);
  EXPECT_EQ(lost_frames(PointFrames{xyz2.data(), 5, 6}, 20, 0.5), (std::vector<char>{0, 0, 0, 1, 0}));
}

TEST(TakePieces, CutsLongLossesInTheirMiddleOnly) {
  const std::vector<char> lost{0, 0, 1, 1, 1, 1, 0, 0, 1, 0, 0, 1, 1, 1};
  const std::vector<FrameRange> pieces = split_at_losses(lost, 3);
  ASSERT_EQ(pieces.size(), 2u);  // the one-frame loss is bridged, the loss at the end stays
  EXPECT_EQ(pieces[0].begin, 0);
  EXPECT_EQ(pieces[0].end, 4);
  EXPECT_EQ(pieces[1].begin, 4);
  EXPECT_EQ(pieces[1].end, 14);
  const FrameRange seen = seen_span(lost, pieces[1]);
  EXPECT_EQ(seen.begin, 6);
  EXPECT_EQ(seen.end, 11);
}

TEST(TakePieces, LossesAtTheStartAndEverywhere) {
  EXPECT_EQ(split_at_losses({1, 1, 1, 1, 0, 0}, 3).size(), 1u);  // nothing seen before: no cut
  const std::vector<char> all{1, 1, 1};
  EXPECT_EQ(split_at_losses(all, 1).size(), 1u);
  EXPECT_EQ(seen_span(all, {0, 3}).begin, -1);
  EXPECT_EQ(split_at_losses({}, 3).size(), 1u);
}

}  // namespace
}  // namespace mocaplabel::robust
