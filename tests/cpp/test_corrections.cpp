// Corrections as hard constraints: where a correction holds (its frame on, along
// its point's trajectory), how it is imposed, and that both labelers keep it.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "mocaplabel/core/corrections.hpp"
#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/robust/robust_label.hpp"
#include "mocaplabel/som/som_labeler.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr std::int32_t kFree = ForcedLabels::kFree;

// The figure turning slowly on the spot, marker m in column m, fragment id = column.
struct FigureTake {
  Index frames, slots;
  std::vector<float> xyz;
  std::vector<std::int32_t> fragments;
  PointFrames view() const { return {xyz.data(), frames, slots}; }
  void hide(Index frame, Index slot) {
    for (int k = 0; k < 3; ++k) xyz[static_cast<size_t>((frame * slots + slot) * 3 + k)] = kNan;
    fragments[static_cast<size_t>(frame * slots + slot)] = -1;
  }
};

FigureTake figure_take(const SkeletonModel& model, Index frames) {
  FigureTake take{frames, model.marker_count(), {}, {}};
  take.xyz.resize(static_cast<size_t>(frames * take.slots * 3));
  take.fragments.resize(static_cast<size_t>(frames * take.slots));
  for (Index f = 0; f < frames; ++f) {
    const double a = 0.01 * static_cast<double>(f);
    for (Index m = 0; m < take.slots; ++m) {
      const Eigen::Vector3d r = model.rest().row(m).transpose();
      float* p = take.xyz.data() + (f * take.slots + m) * 3;
      p[0] = static_cast<float>(std::cos(a) * r.x() - std::sin(a) * r.y());
      p[1] = static_cast<float>(std::sin(a) * r.x() + std::cos(a) * r.y());
      p[2] = static_cast<float>(r.z());
      take.fragments[static_cast<size_t>(f * take.slots + m)] = static_cast<std::int32_t>(m);
    }
  }
  return take;
}

std::int32_t at(const ForcedLabels& forced, const FigureTake& take, Index f, Index s) {
  return forced.data()[f * take.slots + s];
}

TEST(Corrections, HoldFromTheirFrameAlongTheSlotUntilItsGap) {
  const SkeletonModel model = robust_test::figure();
  FigureTake take = figure_take(model, 20);
  take.hide(10, 3);
  const ForcedLabels forced(take.view(), nullptr, {{5, 3, 7}}, model.marker_count());
  for (Index f = 0; f < 20; ++f) EXPECT_EQ(at(forced, take, f, 3), f >= 5 && f < 10 ? 7 : kFree) << f;
  EXPECT_EQ(at(forced, take, 6, 7), kFree);  // the marker's own point is not forced; imposing frees it
}

TEST(Corrections, FollowTheFragmentIntoWhicheverSlotHoldsIt) {
  const SkeletonModel model = robust_test::figure();
  FigureTake take = figure_take(model, 12);
  // From frame 6 on the fragment of column 2 sits in column 4 and the other way round.
  for (Index f = 6; f < 12; ++f) {
    const Index a = f * take.slots + 2, b = f * take.slots + 4;
    std::swap(take.fragments[static_cast<size_t>(a)], take.fragments[static_cast<size_t>(b)]);
    for (int k = 0; k < 3; ++k)
      std::swap(take.xyz[static_cast<size_t>(a * 3 + k)], take.xyz[static_cast<size_t>(b * 3 + k)]);
  }
  const ForcedLabels forced(take.view(), take.fragments.data(), {{3, 2, -1}}, model.marker_count());
  for (Index f = 3; f < 12; ++f) EXPECT_EQ(at(forced, take, f, f < 6 ? 2 : 4), -1) << f;
  EXPECT_EQ(at(forced, take, 7, 2), kFree);
  EXPECT_EQ(at(forced, take, 2, 2), kFree);
}

TEST(Corrections, TheLaterOfTwoOverlappingOnesWins) {
  const SkeletonModel model = robust_test::figure();
  const FigureTake take = figure_take(model, 10);
  const ForcedLabels forced(take.view(), nullptr, {{2, 0, 5}, {6, 1, 5}, {4, 0, 3}}, model.marker_count());
  EXPECT_EQ(at(forced, take, 2, 0), 5);
  EXPECT_EQ(at(forced, take, 4, 0), 3);  // the third overrides the first from its frame on
  EXPECT_EQ(at(forced, take, 6, 1), 5);  // marker 5 moved to column 1 ...
  for (Index f = 6; f < 10; ++f)
    for (Index s = 0; s < take.slots; ++s) EXPECT_EQ(at(forced, take, f, s) == 5, s == 1) << f << " " << s;
}

TEST(Corrections, BadOnesNameWhatIsWrong) {
  const SkeletonModel model = robust_test::figure();
  FigureTake take = figure_take(model, 5);
  take.hide(2, 1);
  const int n = model.marker_count();
  for (const Correction& bad :
       std::vector<Correction>{{5, 0, 1}, {-1, 0, 1}, {0, 99, 1}, {0, 0, n}, {0, 0, -2}, {2, 1, 0}})
    EXPECT_THROW(ForcedLabels(take.view(), nullptr, {bad}, n), InvalidArgument) << bad.frame << " " << bad.column;
}

TEST(Corrections, ImposingTakesTheMarkerOffEveryOtherPoint) {
  std::vector<std::int32_t> forced = {kFree, 2, kFree, -1}, labels = {2, 0, 1, 3};
  std::vector<float> confidence = {0.9f, 0.8f, 0.7f, 0.6f};
  impose_forced(forced.data(), 1, 4, labels.data(), confidence.data());
  EXPECT_EQ(labels, (std::vector<std::int32_t>{-1, 2, 1, -1}));
  EXPECT_EQ(confidence, (std::vector<float>{0.0f, 1.0f, 0.7f, 0.0f}));
}

// A deliberately wrong correction shows that it is held: p1's point called p2
// from frame 10 on along its fragment, which ends in a gap at frame 30. From
// `back` on (10, or 0 where a fragment keeps one label) it is p2.
void expect_held(const Labeling& out, const FigureTake& take, Index back) {
  for (Index f = 0; f < take.frames; ++f)
    for (Index s = 0; s < take.slots; ++s) {
      const std::int32_t label = out.labels[static_cast<size_t>(f * take.slots + s)];
      if (f >= back && f < 30 && s == 0) EXPECT_EQ(label, 1) << f;
      if (f >= back && f < 30 && s != 0) EXPECT_NE(label, 1) << f << " " << s;
      if (f < back && s < 2) EXPECT_EQ(label, s) << f << " " << s;
    }
}

TEST(Corrections, TheRobustLabelerHoldsOneAlongItsFragment) {
  const SkeletonModel model = robust_test::figure();
  FigureTake take = figure_take(model, 60);
  take.hide(30, 0);
  const Labeling plain = robust::robust_label(model, take.view(), take.fragments.data(), {}, 2, {});
  EXPECT_EQ(plain.labels[10 * take.slots], 0);  // right without the correction
  const Labeling out = robust::robust_label(model, take.view(), take.fragments.data(), {}, 2, {}, {{10, 0, 1}});
  // The fragment votes one label over its life: the correction's.
  expect_held(out, take, 0);
}

TEST(Corrections, TheSomHoldsOne) {
  const SkeletonModel model = robust_test::figure();
  FigureTake take = figure_take(model, 60);
  take.hide(30, 0);
  expect_held(som_label(model, take.view(), SomParams{}, 0, {}, {{10, 0, 1}}), take, 10);
}

}  // namespace
}  // namespace mocaplabel
