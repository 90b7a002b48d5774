// Properties of both labelers on takes of every strange shape: each call gives a
// well-formed labeling or throws InvalidArgument, never crashes, hangs or writes a
// label out of range (make sanitize runs these under ASan and UBSan with the index
// checks on). The shapes are drawn from a seed, so a failure names its case.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/robust/robust_label.hpp"
#include "mocaplabel/som/som_labeler.hpp"
#include "test_robust_figure.hpp"

namespace mocaplabel {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

struct Take {
  Index frames = 0, slots = 0;
  std::vector<float> xyz;
  std::vector<std::int32_t> fragments;
  PointFrames view() const { return {xyz.data(), frames, slots}; }
  float* at(Index f, Index s) { return xyz.data() + (f * slots + s) * 3; }
};

// The figure walking on the spot (a rigid turn per frame), markers in shuffled
// slots, fragment ids = marker; then the case's damage.
Take figure_take(const SkeletonModel& model, Index frames, Index extra_slots, std::mt19937& rng) {
  Take take;
  take.frames = frames;
  take.slots = model.marker_count() + extra_slots;
  take.xyz.assign(static_cast<size_t>(frames * take.slots * 3), kNan);
  take.fragments.assign(static_cast<size_t>(frames * take.slots), -1);
  std::vector<int> order(static_cast<size_t>(take.slots));
  for (Index f = 0; f < frames; ++f) {
    const double a = 0.02 * static_cast<double>(f);
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), rng);
    for (int m = 0; m < model.marker_count(); ++m) {
      const Eigen::Vector3d r = model.rest().row(m).transpose();
      const Index s = order[static_cast<size_t>(m)];
      float* p = take.at(f, s);
      p[0] = static_cast<float>(std::cos(a) * r.x() - std::sin(a) * r.y());
      p[1] = static_cast<float>(std::sin(a) * r.x() + std::cos(a) * r.y());
      p[2] = static_cast<float>(r.z());
      take.fragments[static_cast<size_t>(f * take.slots + s)] = m;
    }
  }
  return take;
}

// Every damage the labelers must survive, by number.
enum Damage {
  kNone,
  kGhostCloud,
  kEmptyFrames,
  kOneCoordinateNan,
  kInfinite,
  kHuge,
  kNegativeIds,
  kHugeIds,
  kSparseIds,
  kIdTwiceInAFrame,
  kAllAtOnePoint,
  kOnePoint,
  kDamageCount
};

const char* damage_name(int d) {
  static const char* names[] = {"none",
                                "ghost cloud (10x markers)",
                                "empty frames",
                                "one coordinate NaN",
                                "infinite coordinates",
                                "1e30 coordinates",
                                "negative fragment ids",
                                "huge fragment ids",
                                "sparse fragment ids",
                                "an id twice in a frame",
                                "every point at one position",
                                "one point"};
  return names[d];
}

Take damaged_take(const SkeletonModel& model, Index frames, int damage, std::mt19937& rng) {
  const Index markers = model.marker_count();
  Take take = figure_take(model, frames, damage == kGhostCloud ? 9 * markers : 0, rng);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_int_distribution<Index> slot(0, take.slots - 1);
  for (Index f = 0; f < frames; ++f) {
    for (Index s = 0; s < take.slots; ++s) {
      float* p = take.at(f, s);
      std::int32_t& id = take.fragments[static_cast<size_t>(f * take.slots + s)];
      switch (damage) {
        case kGhostCloud:
          if (std::isnan(p[0])) p[0] = 2 * unit(rng), p[1] = 2 * unit(rng), p[2] = 1 + unit(rng), id = -1;
          break;
        case kEmptyFrames:
          if (f % 3 == 1) p[0] = p[1] = p[2] = kNan, id = -1;
          break;
        case kOneCoordinateNan:
          if (slot(rng) == s) p[1] = kNan;
          break;
        case kInfinite:
          if (slot(rng) == s)
            p[2] = (f % 2) ? std::numeric_limits<float>::infinity() : -std::numeric_limits<float>::infinity();
          break;
        case kHuge:
          if (slot(rng) == s) p[0] = 1e30f;
          break;
        case kNegativeIds:
          if (id >= 0) id = -2 - id;
          break;
        case kHugeIds:
          if (id >= 0) id = std::numeric_limits<std::int32_t>::max() - id;
          break;
        case kSparseIds:
          if (id >= 0) id = id * 1000003 % 2000000000;
          break;
        case kIdTwiceInAFrame:
          if (id >= 0) id = id / 2;
          break;
        case kAllAtOnePoint:
          if (!std::isnan(p[0])) p[0] = 0.1f, p[1] = 0.2f, p[2] = 1.0f;
          break;
        case kOnePoint:
          if (s > 0) p[0] = p[1] = p[2] = kNan, id = -1;
          break;
        default:
          break;
      }
    }
  }
  if (damage == kOnePoint)  // the one point in slot 0 of every frame
    for (Index f = 0; f < frames; ++f)
      if (std::isnan(take.at(f, 0)[0])) take.at(f, 0)[0] = 0.0f, take.at(f, 0)[1] = 0.0f, take.at(f, 0)[2] = 1.0f;
  return take;
}

// A labeling of `take` by `model`: the right sizes, labels of a present point in
// range and -1 elsewhere, confidences in [0, 1].
void expect_well_formed(const Labeling& out, const SkeletonModel& model, const Take& take, const std::string& what) {
  ASSERT_EQ(out.frames, take.frames) << what;
  ASSERT_EQ(out.points, take.slots) << what;
  ASSERT_EQ(out.labels.size(), static_cast<size_t>(take.frames * take.slots)) << what;
  ASSERT_EQ(out.confidence.size(), out.labels.size()) << what;
  const PointFrames view = take.view();
  for (Index f = 0; f < take.frames; ++f)
    for (Index s = 0; s < take.slots; ++s) {
      const size_t c = static_cast<size_t>(f * take.slots + s);
      const std::int32_t l = out.labels[c];
      ASSERT_TRUE(l >= -1 && l < model.marker_count()) << what << ": label " << l << " at " << f << "," << s;
      if (!view.present(f, s)) ASSERT_EQ(l, -1) << what << ": a label on no point at " << f << "," << s;
      ASSERT_TRUE(out.confidence[c] >= 0.0f && out.confidence[c] <= 1.0f)
          << what << ": confidence " << out.confidence[c];
    }
}

// Runs one method; a labeling is checked, InvalidArgument accepted, anything else fails.
template <typename Run>
void expect_labeling_or_invalid(Run run, const SkeletonModel& model, const Take& take, const std::string& what) {
  try {
    expect_well_formed(run(), model, take, what);
  } catch (const InvalidArgument& e) {
    EXPECT_FALSE(std::string(e.what()).empty()) << what;
  }
}

void both_methods(const SkeletonModel& model, const Take& take, const std::string& what,
                  const robust::RobustParams& rp = {}, const SomParams& sp = {}) {
  const PointFrames view = take.view();
  expect_labeling_or_invalid([&] { return robust::robust_label(model, view, take.fragments.data(), rp, 2, {}); }, model,
                             take, "robust, " + what);
  expect_labeling_or_invalid([&] { return robust::robust_label(model, view, nullptr, rp, 2, {}); }, model, take,
                             "robust without fragments, " + what);
  expect_labeling_or_invalid([&] { return som_label(model, view, sp, 7); }, model, take, "som, " + what);
}

TEST(LabelerProperties, EveryDamageOnEveryShortLength) {
  const SkeletonModel model = robust_test::figure();
  for (Index frames : {Index{1}, Index{2}, Index{3}, Index{40}})
    for (int damage = 0; damage < kDamageCount; ++damage) {
      std::mt19937 rng(static_cast<unsigned>(100 * frames + damage));
      const Take take = damaged_take(model, frames, damage, rng);
      both_methods(model, take, std::to_string(frames) + " frames, " + damage_name(damage));
    }
}

TEST(LabelerProperties, NoFramesOrNoPointsIsAnError) {
  const SkeletonModel model = robust_test::figure();
  Take empty;
  empty.slots = 5;
  Take blank;
  blank.frames = 4, blank.slots = 3;
  blank.xyz.assign(4 * 3 * 3, kNan);
  blank.fragments.assign(4 * 3, -1);
  for (const Take* take : {&empty, &blank}) {
    const std::int32_t* ids = take->fragments.empty() ? nullptr : take->fragments.data();
    EXPECT_THROW(robust::robust_label(model, take->view(), ids, {}, 2, {}), InvalidArgument);
    EXPECT_THROW(som_label(model, take->view(), {}, 0), InvalidArgument);
  }
}

TEST(LabelerProperties, TemplatesWithoutExtentAreRefusedAndOddOnesLabel) {
  const SkeletonModel figure = robust_test::figure();
  // One marker, and every marker at one point: no body to fit.
  EXPECT_THROW(SkeletonModel(MarkerSet("one", {"s"}, {-1}, {"m"}, {0}), Positions::Zero(1, 3)), InvalidArgument);
  Positions same = Positions::Constant(figure.marker_count(), 3, 0.5);
  EXPECT_THROW(SkeletonModel(figure.marker_set(), same), InvalidArgument);
  // Two markers at one place, and a segment without markers: odd, but a body.
  Positions twin = figure.rest();
  twin.row(1) = twin.row(0);
  const SkeletonModel twins(figure.marker_set(), twin);
  const MarkerSet& fs = figure.marker_set();
  std::vector<std::string> segments = fs.segment_names();
  std::vector<int> parents = fs.segment_parents();
  segments.push_back("prop");
  parents.push_back(0);
  const SkeletonModel bare_segment(MarkerSet("bare", segments, parents, fs.marker_names(), fs.marker_segments()),
                                   figure.rest());
  for (const SkeletonModel* model : {&twins, &bare_segment}) {
    std::mt19937 rng(5);
    const Take take = damaged_take(*model, 30, kNone, rng);
    both_methods(*model, take, model == &twins ? "two markers at one place" : "a segment without markers");
  }
}

TEST(LabelerProperties, ParametersAtTheirBounds) {
  const SkeletonModel model = robust_test::figure();
  std::mt19937 rng(9);
  const Take take = damaged_take(model, 30, kEmptyFrames, rng);
  robust::RobustParams low, high;
  low.track_gate = low.fill_gate = 1e-9, low.length_tolerance = 1e-9, low.length_slack = 0.0;
  low.confirm_frames = 0, low.init_candidates = 1, low.reinit_share = 1e-9, low.min_confidence = 0.0;
  high.track_gate = high.fill_gate = 0.999999, high.length_tolerance = 0.999999, high.length_slack = 0.999999;
  high.confirm_frames = 100000, high.init_candidates = 1000, high.reinit_share = 1.0, high.min_confidence = 1.0;
  SomParams som_low, som_high;
  som_low.epsilon = 1e-9, som_low.sigma = 1e-9, som_low.lpm = 0.0, som_low.max_iterations = 1, som_low.tolerance = 0.0;
  som_high.epsilon = 1.0, som_high.sigma = 1e3, som_high.lpm = 1.0, som_high.max_iterations = 200;
  both_methods(model, take, "parameters at their lower bounds", low, som_low);
  both_methods(model, take, "parameters at their upper bounds", high, som_high);
  robust::RobustParams off;
  off.backward_pass = off.refine_geometry = off.rigid_fragments = off.mirror_check = off.chain_check = false;
  off.pair_check = off.witness_check = off.shift_check = off.shape_merge = off.fragment_vote = off.cut_swaps = false;
  off.keep_positions = true;
  both_methods(model, take, "every stage off, positions kept", off);
}

}  // namespace
}  // namespace mocaplabel
