#include "robust/witness_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "robust/tracker_constants.hpp"

namespace mocaplabel::robust {
namespace {

// A witness's sign (the template's) must hold in this share of the take's
// frames at least, over at least this many frames: a stretch exchanged is
// the rest, and may be most of it (the MAC jump's knee pair, 57 %).
constexpr double kSignShare = 1.0 / 3.0;
constexpr Index kMinTakeFrames = 20;
// Its sign may turn over along the fragments in at most this share of the
// frames (noise near zero): more is a difference that follows the pose.
constexpr double kMaxFlipShare = 0.01;
// Both its distances steady across the joint (kSteadyJointSpread, as the
// pair check's: a toe's distances to the shank markers follow the ankle).
// Its size (mean of the frames with its sign) at least this many times
// their spread: the two signs are told apart frame by frame.
constexpr double kSeparation = 2.0;
// A stretch is judged over at least this many frames with the witness, by
// its mean: at least this share of the take's size the other way (and the
// template's difference at least this share of the take's), and this many
// standard errors from zero.
constexpr Index kMinStretch = 10;
constexpr double kMinShare = 0.5;
constexpr double kStandardErrors = 4.0;
// Differences under this share of the length tolerance are noise (as the
// shape merge's residuals).
constexpr double kNoise = 0.1;
// A whole take is judged by witnesses seen in this many frames at least,
// this share of them the other way round.
constexpr Index kMinWholeTake = 50;
constexpr double kWholeShare = 0.95;
// Rounds of the check at most, each on the labels the last left: any order
// of four markers of a segment is three exchanges.
constexpr int kRounds = 3;

struct Moments {
  Index n = 0;
  double sum = 0.0, sum2 = 0.0;
  void add(double v) { ++n, sum += v, sum2 += v * v; }
  double mean() const { return sum / static_cast<double>(n); }
  double sd() const { return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean() * mean())); }
};

// A pair (a, b) of one segment's markers and a marker e of an adjacent
// segment; D = |a - e| - |b - e|, counted with the template's sign.
struct Witness {
  int a = -1, b = -1, e = -1;
  double sign = 1.0, template_size = 0.0;  // of D in the template
  Moments agree;  // the take's frames where D has the template's sign
  Index against = 0;
  Moments opposed;  // -D (times the sign) in the other frames
  Moments to_a, to_b;  // |a - e| and |b - e| over the agreeing frames
  // Sign changes from one frame to the next with all three labels on the
  // same fragments: the pose turning D over (a knee flexing), not labels.
  Index flips = 0, last_frame = -2;
  std::array<std::int32_t, 3> last_fragments{};
  bool last_agreed = false;
  double size = 0.0, spread = 0.0;  // the agreeing frames' mean and sd; size 0: no witness
  Moments stretch;  // the open stretch's frames
  // The open stretch's frames, and those where D is a tolerance or more the
  // template's way (shown) or the other (opposed): what a witness whose
  // distances follow the pose still tells when the difference is large.
  Index far_seen = 0, far_shown = 0;
  Moments far_opposed;  // -D (times the sign) in the opposed frames
  // Over the take: how often D turned over by a tolerance either way with
  // all three labels on the same fragments (a foot's markers seen from the
  // shank at push-off: the pose, not the labels).
  Index far_flips = 0;
  // Frames where D is within a tolerance of zero: a difference the pose
  // takes through zero (the hip flexing between an ASIS and a PSIS seen from
  // the thigh) is no witness by its sign, however large elsewhere.
  Index far_near = 0;
  std::array<std::int32_t, 3> far_last_fragments{-1, -1, -1};
  int far_last_state = 0;
};

struct Pair {
  int set = -1, a = -1, b = -1;
  bool told_apart = false;  // by the segment's other markers: whole takes only
  std::vector<size_t> witnesses;
  // Witnesses whose template difference is a tolerance or more, steady or not.
  std::vector<size_t> far;
  Moments length;  // |a - b| in the take as labeled
  // The open stretch: its first frame (-1 = none), the fragments of a's and
  // b's points, and which of the two is labeled when the other's point is
  // an unlabeled one (-1: both labeled).
  Index begin = -1;
  std::int32_t frag_a = -1, frag_b = -1;
  int lone = -1;
};

// Whether the segment's other own markers tell rows i and j apart: some
// distance to them differs by a tolerance (the pair check's votes need that).
bool told_apart_by_own(const FitSet& set, int i, int j, double tolerance) {
  for (int c = 0; c < set.own; ++c)
    if (c != i && c != j && std::abs(set.lengths(i, c) - set.lengths(j, c)) >= tolerance) return true;
  return false;
}

// Every two own markers of each segment, with every marker of the adjacent
// segments as a candidate witness.
void candidates(const BodyModel& body, double tolerance, std::vector<Pair>& pairs, std::vector<Witness>& witnesses) {
  const auto& sets = body.fit_sets();
  const Eigen::MatrixX3d& rest = body.rest();
  for (size_t k = 0; k < sets.size(); ++k) {
    const FitSet& set = sets[k];
    for (int i = 0; i < set.own; ++i)
      for (int j = i + 1; j < set.own; ++j) {
        Pair p;
        p.set = static_cast<int>(k);
        p.told_apart = told_apart_by_own(set, i, j, tolerance);
        p.a = set.markers[static_cast<size_t>(i)], p.b = set.markers[static_cast<size_t>(j)];
        for (size_t q : body.adjacent_sets(k))
          for (int r = 0; r < sets[q].own; ++r) {
            Witness w;
            w.a = p.a, w.b = p.b, w.e = sets[q].markers[static_cast<size_t>(r)];
            const double d = (rest.row(w.a) - rest.row(w.e)).norm() - (rest.row(w.b) - rest.row(w.e)).norm();
            if (d == 0.0) continue;
            w.sign = d > 0.0 ? 1.0 : -1.0;
            w.template_size = std::abs(d) * body.scale();
            p.witnesses.push_back(witnesses.size());
            witnesses.push_back(w);
          }
        if (!p.witnesses.empty()) pairs.push_back(std::move(p));
      }
  }
}

// Labels to slots, one frame at a time.
class LabelSlots {
 public:
  LabelSlots(const PointFrames& take, const std::int32_t* labels, int markers)
      : take_(take), labels_(labels), slot_(static_cast<size_t>(markers)) {}
  void frame(Index f) {
    std::fill(slot_.begin(), slot_.end(), Index{-1});
    for (Index s = 0; s < take_.points; ++s) {
      const std::int32_t m = labels_[f * take_.points + s];
      if (m >= 0 && m < static_cast<std::int32_t>(slot_.size())) slot_[static_cast<size_t>(m)] = s;
    }
  }
  Index operator[](int m) const { return slot_[static_cast<size_t>(m)]; }

 private:
  const PointFrames& take_;
  const std::int32_t* labels_;
  std::vector<Index> slot_;
};

double difference(const PointFrames& take, Index f, Index sa, Index sb, Index se) {
  const Eigen::Vector3d e = take.at(f, se);
  return (take.at(f, sa) - e).norm() - (take.at(f, sb) - e).norm();
}

// The take as labeled: which candidates keep their sign along the
// fragments and are told apart from the other sign, and at what size; how
// far apart each pair is.
bool measure_witnesses(const PointFrames& take, const std::int32_t* fragments, LabelSlots& slot,
                       std::vector<Pair>& pairs, std::vector<Witness>& witnesses, double noise, double steady,
                       double tolerance) {
  auto fragment = [&](Index f, Index s) { return fragments ? fragments[take.cell(f, s)] : std::int32_t{-1}; };
  for (Index f = 0; f < take.frames; ++f) {
    slot.frame(f);
    for (Pair& p : pairs)
      if (slot[p.a] >= 0 && slot[p.b] >= 0) p.length.add((take.at(f, slot[p.a]) - take.at(f, slot[p.b])).norm());
    for (Witness& w : witnesses) {
      const Index sa = slot[w.a], sb = slot[w.b], se = slot[w.e];
      if (sa < 0 || sb < 0 || se < 0) continue;
      const Eigen::Vector3d e = take.at(f, se);
      const double da = (take.at(f, sa) - e).norm(), db = (take.at(f, sb) - e).norm();
      const double v = w.sign * (da - db);
      if (v > 0.0) w.agree.add(v), w.to_a.add(da), w.to_b.add(db);
      else ++w.against, w.opposed.add(-v);
      const std::array<std::int32_t, 3> frags{fragment(f, sa), fragment(f, sb), fragment(f, se)};
      if (w.last_frame == f - 1 && frags == w.last_fragments && (v > 0.0) != w.last_agreed) ++w.flips;
      w.last_frame = f, w.last_fragments = frags, w.last_agreed = v > 0.0;
      const int state = v >= tolerance ? 1 : v <= -tolerance ? -1 : 0;
      w.far_near += state == 0 ? 1 : 0;
      if (frags != w.far_last_fragments) w.far_last_state = 0;
      if (state != 0 && w.far_last_state != 0 && state != w.far_last_state) ++w.far_flips;
      if (state != 0) w.far_last_state = state;
      w.far_last_fragments = frags;
    }
  }
  bool any = false;
  for (Witness& w : witnesses) {
    const auto seen = static_cast<double>(w.agree.n + w.against);
    if (w.agree.n < kMinTakeFrames || static_cast<double>(w.agree.n) < kSignShare * seen) continue;
    if (static_cast<double>(w.flips) > kMaxFlipShare * seen) continue;
    if (w.to_a.sd() >= steady || w.to_b.sd() >= steady) continue;
    const double size = w.agree.mean(), spread = w.agree.sd();
    if (size < noise || size < kSeparation * spread || w.template_size < kMinShare * size) continue;
    w.size = size, w.spread = spread;
    any = true;
  }
  return any;
}

// What a closed stretch's witnesses show: the pair exchanged when enough of
// them show it the other way round (two where the pair has two: a witness's
// own label can be wrong over the stretch, an acromion's label on the other
// acromion shows the temples exchanged) and none as labeled.
struct Evidence {
  int against = 0;
  double mismatch = 0.0;  // summed |mean / size + 1| of those: 0 = exactly the take's the other way round
  bool exchanged = false;
};

Evidence judge(const Pair& p, const std::vector<Witness>& witnesses, double noise) {
  Evidence out, far;
  for (size_t wi : p.far) {
    const Witness& w = witnesses[wi];
    if (w.far_seen < kMinStretch) continue;
    const double seen = static_cast<double>(w.far_seen);
    if (static_cast<double>(w.far_shown) >= kWholeShare * seen) return {};
    if (static_cast<double>(w.far_opposed.n) < kWholeShare * seen) continue;
    // Exchanged, the difference is about the take's the other way round (as
    // the template's where the take never shows it so); far from that it is
    // a third point's (a label on a ghost), no exchange of the two.
    const double size = w.agree.n >= kMinTakeFrames ? w.agree.mean() : w.template_size;
    const double opposed = w.far_opposed.mean();
    if (opposed < kMinShare * size || opposed > size / kMinShare) return {};
    ++far.against;
    far.mismatch += std::abs(opposed / size - 1.0);
  }
  for (size_t wi : p.witnesses) {
    const Witness& w = witnesses[wi];
    const Moments& m = w.stretch;
    if (m.n < kMinStretch) continue;
    const double mean = m.mean();
    const double se = std::max(m.sd(), noise) / std::sqrt(static_cast<double>(m.n));
    // Exchanged, the difference is the take's the other way round; far
    // beyond that it is no exchange of the two (a third marker's label on
    // one of their points), so the witness speaks against it.
    const bool beyond = mean < -(1.0 + kMinShare) * w.size - kSeparation * w.spread;
    if ((mean > kMinShare * w.size && mean > kStandardErrors * se) || beyond) return {};
    if (mean < -kMinShare * w.size && mean < -kStandardErrors * se) {
      ++out.against;
      out.mismatch += std::abs(mean / w.size + 1.0);
    }
  }
  out.exchanged = out.against > 0 && out.against >= std::min<int>(2, static_cast<int>(p.witnesses.size()));
  far.exchanged = far.against >= 2;
  return out.exchanged || !far.exchanged ? out : far;
}

// A stretch a pair's witnesses show exchanged. lone >= 0: one of the two
// was labeled (lone), the other's point unlabeled, on fragment free.
struct Candidate {
  size_t pair;
  Index begin, end;
  Evidence evidence;
  int lone;
  std::int32_t free;
};

// The one unlabeled point of frame f, on a fragment, at the pair's length
// (within the tolerance) from slot s; -1 when none or several.
Index free_mate(const PointFrames& take, const std::int32_t* fragments, const std::int32_t* labels, Index f, Index s,
                double length, double tolerance) {
  const Eigen::Vector3d x = take.at(f, s);
  Index found = -1;
  for (Index q = 0; q < take.points; ++q) {
    const Index c = take.cell(f, q);
    if (labels[c] >= 0 || fragments[c] < 0 || !take.present(f, q)) continue;
    if (std::abs((take.at(f, q) - x).norm() - length) >= tolerance) continue;
    if (found >= 0) return -1;
    found = q;
  }
  return found;
}

// The lone label moves to the free fragment's point, the other label to
// the point the lone one held.
void shift(const Pair& p, const Candidate& c, const PointFrames& take, const std::int32_t* fragments,
           std::int32_t* labels) {
  const int other = c.lone == p.a ? p.b : p.a;
  for (Index f = c.begin; f < c.end; ++f) {
    Index held = -1, free = -1;
    for (Index s = 0; s < take.points; ++s) {
      const Index cell = take.cell(f, s);
      if (labels[cell] == c.lone) held = cell;
      else if (labels[cell] < 0 && fragments[cell] == c.free) free = cell;
    }
    if (held < 0 || free < 0) continue;
    labels[held] = other;
    labels[free] = c.lone;
  }
}

void exchange(const Pair& p, Index begin, Index end, const PointFrames& take, std::int32_t* labels) {
  for (Index c = begin * take.points; c < end * take.points; ++c) {
    if (labels[c] == p.a) labels[c] = p.b;
    else if (labels[c] == p.b) labels[c] = p.a;
  }
}

// A whole take the other way round: where the template is another
// subject's, noise or a ghost can tip the start to a pair's exchange that no
// stretch shows (every frame agrees with every other). Witnesses that need
// no steady distance then still tell, when the difference is large: the
// thigh markers are nearer a shank's upper marker than its front one by
// centimetres in any pose. The pair is exchanged over the take when two
// witnesses or more show it the other way round in nearly every frame, by
// a tolerance or more (and the template's difference is that large too),
// and none shows it as labeled so; one pair per segment, the best shown,
// and none where two pairs of a segment are shown alike.
int exchange_whole_takes(const std::vector<Pair>& pairs, const std::vector<Witness>& witnesses, const BodyModel& body,
                         const PointFrames& take, std::int32_t* labels, double tolerance) {
  struct Shown {
    int against = 0;
    bool for_labels = false;
  };
  auto shown = [&](const Pair& p) {
    Shown out;
    for (size_t wi : p.witnesses) {
      const Witness& w = witnesses[wi];
      const auto seen = static_cast<double>(w.agree.n + w.against);
      if (seen < static_cast<double>(kMinWholeTake) || w.template_size < tolerance) continue;
      if (static_cast<double>(w.against) >= kWholeShare * seen && w.opposed.mean() >= tolerance) ++out.against;
      if (static_cast<double>(w.agree.n) >= kWholeShare * seen && w.agree.mean() >= tolerance) out.for_labels = true;
    }
    return out;
  };
  int exchanged = 0;
  for (size_t k = 0; k < body.fit_sets().size(); ++k) {
    int best = -1, best_against = 1, ties = 0;
    for (size_t i = 0; i < pairs.size(); ++i) {
      if (pairs[i].set != static_cast<int>(k)) continue;
      const Shown sh = shown(pairs[i]);
      if (sh.for_labels || sh.against < 2) continue;
      if (sh.against > best_against) best = static_cast<int>(i), best_against = sh.against, ties = 0;
      else if (sh.against == best_against) ++ties;
    }
    if (best < 0 || ties > 0) continue;
    exchange(pairs[static_cast<size_t>(best)], 0, take.frames, take, labels);
    ++exchanged;
  }
  return exchanged;
}

// One round: whole takes, then stretches, on the labels as they are.
int witness_round(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments, std::int32_t* labels,
                  double tolerance) {
  const double noise = kNoise * tolerance;
  const double steady = tracker_detail::kSteadyJointSpread * tolerance;
  std::vector<Pair> pairs;
  std::vector<Witness> witnesses;
  candidates(body, tolerance, pairs, witnesses);
  if (pairs.empty()) return 0;
  LabelSlots slot(take, labels, body.marker_count());
  bool any = measure_witnesses(take, fragments, slot, pairs, witnesses, noise, steady, tolerance);
  // Whole takes first, over every pair of a segment (a template of another
  // build can tell a pair apart by lengths that mislead), then the
  // stretches, measured again on the labels as they are after if any changed.
  const int whole = exchange_whole_takes(pairs, witnesses, body, take, labels, tolerance);
  if (whole > 0) {
    pairs.clear();
    witnesses.clear();
    candidates(body, tolerance, pairs, witnesses);
    any = measure_witnesses(take, fragments, slot, pairs, witnesses, noise, steady, tolerance);
  }
  // The stretches: by large differences any pair; by steady witnesses only
  // pairs the segment's other markers do not tell apart (the rest are the
  // pair check's).
  for (Pair& p : pairs) {
    for (size_t wi : p.witnesses) {
      const Witness& w = witnesses[wi];
      const auto seen = static_cast<double>(w.agree.n + w.against);
      if (w.template_size >= tolerance && static_cast<double>(w.far_flips) <= kMaxFlipShare * seen &&
          static_cast<double>(w.far_near) <= (1.0 - kWholeShare) * seen)
        p.far.push_back(wi);
    }
  }
  if (!any && std::all_of(pairs.begin(), pairs.end(), [](const Pair& p) { return p.far.empty(); })) return whole;
  for (Pair& p : pairs)
    if (p.told_apart) p.witnesses.clear();
  for (Pair& p : pairs)
    p.witnesses.erase(
        std::remove_if(p.witnesses.begin(), p.witnesses.end(), [&](size_t w) { return witnesses[w].size == 0.0; }),
        p.witnesses.end());

  std::vector<Candidate> found;
  auto close = [&](size_t k, Index end) {
    Pair& p = pairs[k];
    if (p.begin >= 0) {
      const Evidence e = judge(p, witnesses, noise);
      if (e.exchanged) found.push_back({k, p.begin, end, e, p.lone, p.lone == p.a ? p.frag_b : p.frag_a});
    }
    for (size_t wi : p.witnesses) witnesses[wi].stretch = Moments{};
    for (size_t wi : p.far) {
      Witness& w = witnesses[wi];
      w.far_seen = w.far_shown = 0;
      w.far_opposed = Moments{};
    }
    p.begin = -1;
  };
  auto fragment = [&](Index f, Index s) { return fragments ? fragments[take.cell(f, s)] : std::int32_t{-1}; };
  // Stretches as in the pair check: both labeled, on the same fragments.
  // Where one of the two is labeled and the other's label on no point (a
  // label back after a gap on its mate's point, its own point left free),
  // the one unlabeled point at the pair's distance stands in for the other.
  for (Index f = 0; f < take.frames; ++f) {
    slot.frame(f);
    for (size_t k = 0; k < pairs.size(); ++k) {
      Pair& p = pairs[k];
      if (p.witnesses.empty() && p.far.empty()) continue;
      Index sa = slot[p.a], sb = slot[p.b];
      int lone = -1;
      if (fragments && (sa < 0) != (sb < 0) && p.length.n > 0) {
        const Index q = free_mate(take, fragments, labels, f, sa >= 0 ? sa : sb, p.length.mean(), tolerance);
        if (q >= 0) {
          lone = sa >= 0 ? p.a : p.b;
          (sa >= 0 ? sb : sa) = q;
        }
      }
      if (sa < 0 || sb < 0) {
        close(k, f);
        p.frag_a = p.frag_b = -1;
        continue;
      }
      const std::int32_t fa = fragment(f, sa), fb = fragment(f, sb);
      if (fragments && (fa < 0 || fb < 0 || fa != p.frag_a || fb != p.frag_b || lone != p.lone)) close(k, f);
      p.frag_a = fa, p.frag_b = fb, p.lone = lone;
      if (p.begin < 0) p.begin = f;
      for (size_t wi : p.witnesses) {
        Witness& w = witnesses[wi];
        if (slot[w.e] >= 0) w.stretch.add(w.sign * difference(take, f, sa, sb, slot[w.e]));
      }
      for (size_t wi : p.far) {
        Witness& w = witnesses[wi];
        if (slot[w.e] < 0) continue;
        const double v = w.sign * difference(take, f, sa, sb, slot[w.e]);
        ++w.far_seen;
        w.far_shown += v >= tolerance ? 1 : 0;
        if (v <= -tolerance) w.far_opposed.add(-v);
      }
    }
  }
  for (size_t k = 0; k < pairs.size(); ++k) close(k, take.frames);

  // One exchange per segment and frame: the true exchange of two of three
  // markers makes the other two pairs look exchanged too (a label of each
  // on a wrong point), so where a segment's candidates overlap, the one
  // more witnesses show, and more exactly, is taken.
  std::sort(found.begin(), found.end(), [](const Candidate& x, const Candidate& y) {
    if (x.evidence.against != y.evidence.against) return x.evidence.against > y.evidence.against;
    return x.evidence.mismatch / x.evidence.against < y.evidence.mismatch / y.evidence.against;
  });
  std::vector<const Candidate*> taken;
  for (const Candidate& c : found) {
    const bool overlaps = std::any_of(taken.begin(), taken.end(), [&](const Candidate* t) {
      return pairs[t->pair].set == pairs[c.pair].set && t->begin < c.end && c.begin < t->end;
    });
    if (overlaps) continue;
    taken.push_back(&c);
    if (c.lone < 0) exchange(pairs[c.pair], c.begin, c.end, take, labels);
    else shift(pairs[c.pair], c, take, fragments, labels);
  }
  return whole + static_cast<int>(taken.size());
}

}  // namespace

int exchange_witnessed_stretches(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                                 std::int32_t* labels, double tolerance) {
  int total = 0;
  for (int round = 0; round < kRounds; ++round) {
    const int now = witness_round(body, take, fragments, labels, tolerance);
    if (now == 0) break;
    total += now;
  }
  return total;
}

}  // namespace mocaplabel::robust
