// Cutting swapped trajectories: cuts exactly where two fragments exchanged
// ids, and nowhere on noisy co-moving or close-crossing trajectories.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "robust/fragment_cuts.hpp"

namespace mocaplabel::robust {
namespace {

constexpr Index kFrames = 120;

// Markers on circles of their own (radius, phase, height, angular speed) with
// Gaussian noise, one per slot; fragment id = marker (slot order shuffled
// per frame so slots say nothing).
struct Take {
  std::vector<float> xyz;
  std::vector<std::int32_t> ids;
  std::vector<int> marker;  // per cell: which marker it is
  Index points = 0;

  PointFrames view() const { return {xyz.data(), kFrames, points}; }
};

struct Circle {
  double radius, phase, height, speed;
};

Take make_take(const std::vector<Circle>& markers, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  // Unit draws scaled by the noise: a normal distribution of spread 0 is undefined.
  std::normal_distribution<double> unit(0.0, 1.0);
  auto n = [&](std::mt19937& r) { return noise * unit(r); };
  Take take;
  take.points = static_cast<Index>(markers.size());
  take.xyz.resize(static_cast<size_t>(kFrames * take.points * 3));
  take.ids.resize(static_cast<size_t>(kFrames * take.points));
  take.marker.resize(take.ids.size());
  std::vector<int> order(markers.size());
  for (Index f = 0; f < kFrames; ++f) {
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), rng);
    for (Index s = 0; s < take.points; ++s) {
      const Circle& c = markers[static_cast<size_t>(order[static_cast<size_t>(s)])];
      const double a = c.phase + c.speed * static_cast<double>(f);
      const size_t cell = static_cast<size_t>(f * take.points + s);
      take.xyz[cell * 3 + 0] = static_cast<float>(c.radius * std::cos(a) + n(rng));
      take.xyz[cell * 3 + 1] = static_cast<float>(c.radius * std::sin(a) + n(rng));
      take.xyz[cell * 3 + 2] = static_cast<float>(c.height + n(rng));
      take.ids[cell] = order[static_cast<size_t>(s)];
      take.marker[cell] = order[static_cast<size_t>(s)];
    }
  }
  return take;
}

// Exchanges the ids of two fragments from frame t on.
void swap_ids(Take& take, Index t, std::int32_t a, std::int32_t b) {
  for (size_t c = static_cast<size_t>(t * take.points); c < take.ids.size(); ++c)
    if (take.ids[c] == a) take.ids[c] = b;
    else if (take.ids[c] == b) take.ids[c] = a;
}

// Per frame, whether any cell's piece differs from the one its fragment had the frame before.
std::vector<Index> cut_frames(const Take& take, const std::vector<std::int32_t>& pieces) {
  std::vector<Index> out;
  for (Index f = 1; f < kFrames; ++f) {
    bool cut = false;
    for (Index s = 0; s < take.points; ++s)
      for (Index r = 0; r < take.points; ++r) {
        const size_t now = static_cast<size_t>(f * take.points + s),
                     before = static_cast<size_t>((f - 1) * take.points + r);
        if (take.ids[now] == take.ids[before] && pieces[now] != pieces[before]) cut = true;
      }
    if (cut) out.push_back(f);
  }
  return out;
}

// A rigid ring of markers 3 cm apart turning fast (a hand), plus a slower one.
std::vector<Circle> ring() {
  std::vector<Circle> m;
  for (int i = 0; i < 6; ++i) m.push_back({0.30, 0.1 * i, 1.0, 0.08});
  for (int i = 0; i < 4; ++i) m.push_back({0.50, 0.06 * i, 0.5, -0.02});
  return m;
}

TEST(RobustFragmentCuts, NoCutsOnNoisyCoMovingTrajectories) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    const Take take = make_take(ring(), 0.002, seed);
    const auto pieces = cut_swapped_fragments(take.view(), take.ids.data());
    EXPECT_TRUE(cut_frames(take, pieces).empty()) << "seed " << seed;
  }
}

TEST(RobustFragmentCuts, NoCutWhereTwoMarkersCrossCloseWithoutSwapping) {
  // Opposite directions on circles 1.5 cm apart in height: they pass within 1.5 cm.
  const Take take = make_take({{0.3, 0.0, 1.0, 0.05}, {0.3, 6.0, 1.015, -0.05}}, 0.002, 7);
  const auto pieces = cut_swapped_fragments(take.view(), take.ids.data());
  EXPECT_TRUE(cut_frames(take, pieces).empty());
}

TEST(RobustFragmentCuts, CutsBothFragmentsExactlyWhereTheySwapped) {
  Take take = make_take(ring(), 0.002, 3);
  swap_ids(take, 40, 1, 2);  // neighbours on the fast ring, 3 cm apart
  swap_ids(take, 90, 7, 8);  // on the slow one
  swap_ids(take, 100, 2, 3);  // a fragment swapped twice
  const auto pieces = cut_swapped_fragments(take.view(), take.ids.data());
  EXPECT_EQ(cut_frames(take, pieces), (std::vector<Index>{40, 90, 100}));
  // Every piece is one marker.
  std::vector<int> marker_of(pieces.size(), -1);
  for (size_t c = 0; c < pieces.size(); ++c) {
    ASSERT_GE(pieces[c], 0);
    int& m = marker_of[static_cast<size_t>(pieces[c])];
    if (m < 0) m = take.marker[c];
    EXPECT_EQ(m, take.marker[c]) << "piece " << pieces[c];
  }
}

TEST(RobustFragmentCuts, EmptySlotsAndPointsWithoutFragmentStayWithout) {
  Take take = make_take(ring(), 0.0, 1);
  take.ids[5] = -1;
  take.xyz[7 * 3] = std::nanf("");
  const auto pieces = cut_swapped_fragments(take.view(), take.ids.data());
  EXPECT_EQ(pieces[5], -1);
  EXPECT_EQ(pieces[7], -1);
  for (size_t c = 0; c < pieces.size(); ++c)
    if (c != 5 && c != 7) EXPECT_GE(pieces[c], 0);
}

}  // namespace
}  // namespace mocaplabel::robust
