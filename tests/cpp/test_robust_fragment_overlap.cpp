// Two fragments seen together in a frame are two points: the weaker claim to
// a label they share is dropped, a label taken over after the other ended is not.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "robust/fragment_overlap.hpp"

namespace mocaplabel::robust {
namespace {

// A take of `frames` x 2 slots, every point present (positions do not matter).
struct TwoSlots {
  explicit TwoSlots(Index frames) : xyz(static_cast<size_t>(frames * 2 * 3), 0.0f) {
    take.xyz = xyz.data();
    take.frames = frames;
    take.points = 2;
  }
  std::vector<float> xyz;
  PointFrames take;
};

TEST(RobustFragmentOverlap, GhostBesideTheMarkerLosesTheLabel) {
  // Slot 0: the marker's fragment 7 on frames 0-19, labeled 3 except in
  // frames 8-11, where the ghost (fragment 9, slot 1, frames 6-11) held 3.
  TwoSlots t(20);
  std::vector<std::int32_t> frag(40, -1), labels(40, -1);
  std::vector<float> conf(40, 0.0f);
  for (Index f = 0; f < 20; ++f) {
    frag[static_cast<size_t>(2 * f)] = 7;
    if (f < 8 || f > 11) labels[static_cast<size_t>(2 * f)] = 3, conf[static_cast<size_t>(2 * f)] = 1.0f;
  }
  for (Index f = 6; f < 12; ++f) {
    frag[static_cast<size_t>(2 * f + 1)] = 9;
    if (f >= 8) labels[static_cast<size_t>(2 * f + 1)] = 3, conf[static_cast<size_t>(2 * f + 1)] = 1.0f;
  }
  for (Index f = 0; f < 6; ++f) t.xyz[static_cast<size_t>((2 * f + 1) * 3)] = std::nanf("");
  for (Index f = 12; f < 20; ++f) t.xyz[static_cast<size_t>((2 * f + 1) * 3)] = std::nanf("");
  EXPECT_EQ(drop_coexisting_claims(t.take, frag.data(), labels.data(), conf.data()), 1);
  for (Index f = 0; f < 20; ++f) {
    EXPECT_EQ(labels[static_cast<size_t>(2 * f + 1)], -1) << f;
    EXPECT_EQ(labels[static_cast<size_t>(2 * f)], f < 8 || f > 11 ? 3 : -1) << f;
  }
}

TEST(RobustFragmentOverlap, LabelTakenOverAfterTheOtherEndedIsKept) {
  // Fragment 1 (slot 0, frames 0-9) is marker 0 throughout; fragment 2 (slot
  // 1, frames 0-19) is marker 1, then marker 0 once fragment 1 has ended (a
  // trajectory that swapped): they share label 0 but never both carry or
  // lack it in one frame.
  TwoSlots t(20);
  std::vector<std::int32_t> frag(40, -1), labels(40, -1);
  std::vector<float> conf(40, 1.0f);
  for (Index f = 0; f < 20; ++f) {
    if (f < 10) frag[static_cast<size_t>(2 * f)] = 1, labels[static_cast<size_t>(2 * f)] = 0;
    else t.xyz[static_cast<size_t>(2 * f * 3)] = std::nanf("");
    frag[static_cast<size_t>(2 * f + 1)] = 2;
    labels[static_cast<size_t>(2 * f + 1)] = f < 10 ? 1 : 0;
  }
  const std::vector<std::int32_t> before = labels;
  EXPECT_EQ(drop_coexisting_claims(t.take, frag.data(), labels.data(), conf.data()), 0);
  EXPECT_EQ(labels, before);
}

TEST(RobustFragmentOverlap, MainLabelBeatsAnotherFragmentsMinority) {
  // Fragment 1 (slot 0, frames 0-29) is mostly marker 0 but carries 1 in
  // frames 20-29 (an exchange for a while); fragment 2 (slot 1, frames 22-29)
  // is marker 1, labeled in 22-25 only. Fragment 1 has more support for 1,
  // but 1 is only its minority label: it loses it, fragment 2 keeps it.
  TwoSlots t(30);
  std::vector<std::int32_t> frag(60, -1), labels(60, -1);
  std::vector<float> conf(60, 1.0f);
  for (Index f = 0; f < 30; ++f) {
    frag[static_cast<size_t>(2 * f)] = 1;
    labels[static_cast<size_t>(2 * f)] = f < 20 ? 0 : 1;
    if (f < 22) t.xyz[static_cast<size_t>((2 * f + 1) * 3)] = std::nanf("");
    else frag[static_cast<size_t>(2 * f + 1)] = 2;
    if (f >= 22 && f < 26) labels[static_cast<size_t>(2 * f + 1)] = 1;
  }
  EXPECT_EQ(drop_coexisting_claims(t.take, frag.data(), labels.data(), conf.data()), 1);
  for (Index f = 0; f < 30; ++f) {
    EXPECT_EQ(labels[static_cast<size_t>(2 * f)], f < 20 ? 0 : -1) << f;
    EXPECT_EQ(labels[static_cast<size_t>(2 * f + 1)], f >= 22 && f < 26 ? 1 : -1) << f;
  }
}

TEST(RobustFragmentOverlap, AClaimDroppedItselfDropsNoOther) {
  // Label 0: the elbow's trajectory (fragment 1, slot 0, frames 0-19,
  // labeled in 0-14), the bicep's point carrying the elbow's label for a
  // while (fragment 2, slot 1, frames 0-39, labeled 0 in 15-26) and the
  // elbow's next trajectory (fragment 3, slot 0, frames 20-39, labeled in
  // 27-36). Fragment 2 meets both and is stronger than the third, weaker
  // than the first: it loses the label to the first, and so takes it off
  // nobody; the third keeps it.
  TwoSlots t(40);
  std::vector<std::int32_t> frag(80, -1), labels(80, -1);
  std::vector<float> conf(80, 1.0f);
  for (Index f = 0; f < 40; ++f) {
    frag[static_cast<size_t>(2 * f)] = f < 20 ? 1 : 3;
    if (f < 15 || (f >= 27 && f < 37)) labels[static_cast<size_t>(2 * f)] = 0;
    frag[static_cast<size_t>(2 * f + 1)] = 2;
    if (f >= 15 && f < 27) labels[static_cast<size_t>(2 * f + 1)] = 0;
  }
  EXPECT_EQ(drop_coexisting_claims(t.take, frag.data(), labels.data(), conf.data()), 1);
  for (Index f = 0; f < 40; ++f) {
    EXPECT_EQ(labels[static_cast<size_t>(2 * f)], f < 15 || (f >= 27 && f < 37) ? 0 : -1) << f;
    EXPECT_EQ(labels[static_cast<size_t>(2 * f + 1)], -1) << f;
  }
}

}  // namespace
}  // namespace mocaplabel::robust
