#include "robust/rigid_fragments.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace mocaplabel::robust {
namespace {

// Frames examined, spread over the take: enough to see a limb swing many
// times, few enough to stay cheap on hour-long takes.
constexpr Index kMaxSamples = 2000;
// A fragment is free when nearly none of it carries a label.
constexpr double kFreeShare = 0.9;
// Adult segment lengths differ by up to about a third between builds; a
// distance beyond twice or below half the template's is another body part.
constexpr double kMinRatio = 0.5, kMaxRatio = 2.0;
// Adoptions per marker of the body at most (an adoption may free a point
// another marker then wants, so there can be more than one per marker).
constexpr int kMostAdoptionsPerMarker = 4;

struct Sample {
  Index k;  // index into the sampled frames
  Index slot;  // slot of the point in that frame
};

enum class Keeps : char { unjudged, yes, no };

// How one set of a marker's samples keeps its distances to its mates.
struct Judgement {
  std::vector<Keeps> mate;  // per neighbour of the marker (BodyModel::neighbours order)
  int keeps = 0;  // mates whose distance stays within the tolerance
  int breaks = 0;  // mates whose distance does not
  bool in_range = true;  // every judged distance within the template's plausible range
  int own_keeps = 0;  // of the keeps: mates on the marker's own segment
  int own_breaks = 0;  // of the breaks: mates on the marker's own segment
  bool own_within = true;  // every judged own-segment distance within the segment's plausible size
  double misfit = 0.0;  // mean |log(median / template length)| over the judged mates
};

class RigidFragments {
 public:
  RigidFragments(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                 const RigidFragmentOptions& options, std::int32_t* labels, float* confidence)
      : body_(body), take_(take), fragments_(fragments), opt_(options), labels_(labels), conf_(confidence) {
    const Index stride = std::max<Index>(1, take.frames / kMaxSamples);
    for (Index f = 0; f < take.frames; f += stride) frames_.push_back(f);
    slot_of_.assign(frames_.size() * static_cast<size_t>(body.marker_count()), -1);
    for (size_t k = 0; k < frames_.size(); ++k)
      for (Index s = 0; s < take.points; ++s) {
        const Index c = take.cell(frames_[k], s);
        if (labels[c] >= 0 && take.present(frames_[k], s)) slot(static_cast<Index>(k), labels[c]) = s;
        if (fragments[c] >= 0 && take.present(frames_[k], s)) ids_.push_back(fragments[c]);
      }
    depth_.assign(static_cast<size_t>(body.marker_count()), 0);
    extent_.assign(static_cast<size_t>(body.marker_count()), 0.0);
    const auto& sets = body.fit_sets();
    std::vector<int> set_depth(sets.size(), 0);
    for (size_t i = 0; i < sets.size(); ++i) {  // parent-first: a parent's depth is known
      if (static_cast<int>(sets[i].markers.size()) == sets[i].own) continue;
      const int parent = body.fit_set_of_marker()[static_cast<size_t>(sets[i].markers.back())];
      if (parent >= 0) set_depth[i] = set_depth[static_cast<size_t>(parent)] + 1;
    }
    for (int m = 0; m < body.marker_count(); ++m) {
      const int f = body.fit_set_of_marker()[static_cast<size_t>(m)];
      if (f < 0) continue;
      depth_[static_cast<size_t>(m)] = set_depth[static_cast<size_t>(f)];
      const auto& set = sets[static_cast<size_t>(f)];
      extent_[static_cast<size_t>(m)] = set.lengths.topLeftCorner(set.own, set.own).maxCoeff();
    }
    std::sort(ids_.begin(), ids_.end());
    ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
    span_.assign(ids_.size(), {take.frames, -1});
    for (Index f = 0; f < take.frames; ++f)
      for (Index s = 0; s < take.points; ++s) {
        const std::int32_t id = fragments[take.cell(f, s)];
        const size_t i = id >= 0 ? index_of(id) : ids_.size();
        if (i == ids_.size() || ids_[i] != id) continue;
        span_[i].first = std::min(span_[i].first, f);
        span_[i].second = f;
      }
    samples_.assign(ids_.size(), {});
    for (size_t k = 0; k < frames_.size(); ++k)
      for (Index s = 0; s < take.points; ++s) {
        const std::int32_t id = fragments[take.cell(frames_[k], s)];
        if (id >= 0 && take.present(frames_[k], s)) samples_[index_of(id)].push_back({static_cast<Index>(k), s});
      }
    size_t sampled = 0;
    for (const auto& at : samples_) sampled += at.size();
    free_at_.assign(sampled, 2);  // neither free nor labeled: every fragment differs at first
    free_of_.resize(samples_.size());
    free_enough_.assign(samples_.size(), 0);
    frame_fragments_.resize(frames_.size());
    for (size_t i = 0; i < samples_.size(); ++i)
      for (const Sample& x : samples_[i]) frame_fragments_[static_cast<size_t>(x.k)].push_back(i);
    changed_fragments([](size_t) {});
    dependents_.resize(static_cast<size_t>(body.marker_count()));
    for (int m = 0; m < body.marker_count(); ++m) {
      dependents_[static_cast<size_t>(m)].push_back(m);
      for (const Neighbour& n : body.neighbours()[static_cast<size_t>(m)])
        dependents_[static_cast<size_t>(n.marker)].push_back(m);
    }
  }

  int run() {
    const int n_markers = body_.marker_count();
    // Best first over all markers: parent segments first (a limb's marker is
    // judged by its distance to the marker at its joint, so that one must be
    // right first: an elbow on a torso point makes the true elbow look like a
    // wrist), then the closest fit to the template's lengths (a fragment
    // that fits one marker closely goes to it before a marker of another
    // segment takes it).
    // Each adoption makes a free fragment labeled but may free the one the
    // marker had: the bound keeps two markers from trading points forever.
    const int most = kMostAdoptionsPerMarker * n_markers;
    int adopted = 0;
    ChoiceCache caches[2] = {ChoiceCache(*this, false), ChoiceCache(*this, true)};
    while (adopted < most) {
      int pick = -1;
      std::optional<Choice> best;
      // Markers placed elsewhere than on the template come last, once every
      // marker the template's lengths can find has its point.
      for (bool off_template : {false, true}) {
        for (int m = 0; m < n_markers; ++m) {
          const auto& c = caches[off_template].choice(m);
          if (!c) continue;
          const bool first = !best || depth_[static_cast<size_t>(m)] < depth_[static_cast<size_t>(pick)] ||
                             (depth_[static_cast<size_t>(m)] == depth_[static_cast<size_t>(pick)] &&
                              c->judgement.misfit < best->judgement.misfit);
          if (first) best = c, pick = m;
        }
        if (best) break;
      }
      if (!best) {
        if (!displace_one()) break;
        for (auto& cache : caches) cache.reset();
        changed_fragments([](size_t) {});
        ++adopted;
        continue;
      }
      pick = closest_lacking(pick, *best);
      const int mate = exchange_mate(pick, best->free);
      if (mate >= 0) exchange_through(pick, mate, ids_[best->fragment]);
      else take_fragment(pick, ids_[best->fragment]);
      const std::vector<size_t> seen = seen_with(best->fragment);
      for (auto& cache : caches) {
        cache.relabeled(pick, seen);
        if (mate >= 0) cache.relabeled(mate, seen);
      }
      changed_fragments([&](size_t i) {
        for (auto& cache : caches) cache.changed(i);
      });
      ++adopted;
    }
    return adopted;
  }

 private:
  Index& slot(Index k, int m) {
    return slot_of_[static_cast<size_t>(k) * static_cast<size_t>(body_.marker_count()) + static_cast<size_t>(m)];
  }
  size_t index_of(std::int32_t id) const {
    return static_cast<size_t>(std::lower_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
  }
  std::int32_t label_at(const Sample& x) const {
    return labels_[frames_[static_cast<size_t>(x.k)] * take_.points + x.slot];
  }

  // The distances' median, and whether their 90th percentile deviation from
  // it is within `tolerance` (counted, not sorted: only the answer is needed).
  static std::pair<double, bool> median_and_keeps(std::vector<double>& d, double tolerance) {
    auto mid = d.begin() + static_cast<long>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    const double median = *mid;
    // The deviation at rank 9n/10 (0-based) is within the tolerance when no
    // more than n - 1 - 9n/10 deviations exceed it.
    const size_t may_exceed = d.size() - 1 - d.size() * 9 / 10;
    size_t exceed = 0;
    for (double x : d)
      if (std::abs(x - median) > tolerance && ++exceed > may_exceed) return {median, false};
    return {median, true};
  }

  // Whether the distances' median (the element at n/2 once sorted) lies
  // below or above the template's plausible range for `length`.
  static bool median_out_of_range(const std::vector<double>& d, double length) {
    size_t below = 0, above = 0;
    for (double x : d) below += x < kMinRatio * length ? 1 : 0, above += x > kMaxRatio * length ? 1 : 0;
    return below >= d.size() / 2 + 1 || above >= d.size() - d.size() / 2;
  }

  // How marker m on these samples keeps its distances to its mates. With
  // `hopeless` given, the judgement stops (incomplete) as soon as it says so.
  template <class Hopeless>
  Judgement judge(int m, const std::vector<Sample>& at, Hopeless&& hopeless, bool stops = true) {
    Judgement j;
    const auto& mates = body_.neighbours()[static_cast<size_t>(m)];
    j.mate.assign(mates.size(), Keeps::unjudged);
    for (size_t i = 0; i < mates.size(); ++i) {
      const Neighbour& n = mates[i];
      distances_.clear();
      for (const Sample& x : at) {
        const Index s = slot(x.k, n.marker);
        if (s < 0 || s == x.slot) continue;
        const Index f = frames_[static_cast<size_t>(x.k)];
        distances_.push_back((take_.at(f, x.slot) - take_.at(f, s)).norm());
      }
      if (static_cast<Index>(distances_.size()) < opt_.min_frames) continue;
      // A median out of the template's range, counted before it is selected:
      // where that alone rules the candidate out (whatever this mate's other
      // checks say, they can only add to it), the judgement stops here.
      if (stops && j.in_range && median_out_of_range(distances_, n.length)) {
        j.in_range = false;
        if (hopeless(j)) return j;
        j.in_range = true;
      }
      const auto [median, keeps] = median_and_keeps(distances_, opt_.tolerance);
      j.mate[i] = keeps ? Keeps::yes : Keeps::no;
      ++(keeps ? j.keeps : j.breaks);
      if (median < kMinRatio * n.length || median > kMaxRatio * n.length) j.in_range = false;
      if (!n.across_joint) {
        ++(keeps ? j.own_keeps : j.own_breaks);
        if (median > kMaxRatio * extent_[static_cast<size_t>(m)]) j.own_within = false;
      }
      j.misfit += std::abs(std::log(std::max(median, 1e-9) / std::max(n.length, 1e-9)));
      if (hopeless(j)) return j;
    }
    if (j.keeps + j.breaks > 0) j.misfit /= j.keeps + j.breaks;
    return j;
  }
  Judgement judge(int m, const std::vector<Sample>& at) {
    return judge(m, at, [](const Judgement&) { return false; }, false);
  }

  // Whether the candidate's samples (free points of one fragment) are a
  // better marker m than m's labels in the same frames: where m is labeled
  // there, its labels must break a distance the candidate keeps, and the
  // candidate must keep every distance they keep (a correct marker whose
  // distance across a joint varies must not lose its labels to a point of
  // its own segment); where m is unlabeled, the candidate must keep at least
  // one distance and break none.
  bool better_than_labels(int m, const std::vector<Sample>& candidate, const Judgement& j, std::vector<Sample>& now) {
    now.clear();
    for (const Sample& x : candidate) {
      const Index s = slot(x.k, m);
      if (s >= 0) now.push_back({x.k, s});
    }
    if (static_cast<Index>(now.size()) < opt_.min_frames) return true;
    const Judgement current = judge(m, now);
    bool fixes = false;
    for (size_t i = 0; i < j.mate.size(); ++i) {
      if (current.mate[i] == Keeps::yes && j.mate[i] != Keeps::yes) return false;
      if (current.mate[i] == Keeps::no && j.mate[i] == Keeps::yes) fixes = true;
    }
    return fixes;
  }

  // The judgement of marker m on these samples if it keeps every distance it
  // is judged on, within the template's range.
  std::optional<Judgement> fits(int m, const std::vector<Sample>& at, bool off_template) {
    // Most candidates break a distance early: stop judging them once neither
    // way below can take them (most of this stage's time on a poor fit).
    const auto hopeless = [off_template](const Judgement& j) {
      const bool all_lost = j.breaks > 0 || !j.in_range;
      const bool segment_lost = !off_template || j.own_breaks > 0 || !j.own_within;
      return all_lost && segment_lost;
    };
    Judgement j = judge(m, at, hopeless);
    const bool keeps_all = j.keeps > 0 && j.breaks == 0 && j.in_range;
    // A marker the subject wears elsewhere on the segment than the
    // template's (an offset marker on the back) fits none of the template's
    // distances, but its point still moves rigidly with two or more markers
    // of its segment: where the marker has no label at all, that is enough
    // (a limb's distance across a joint may then break).
    const bool on_segment = off_template && j.own_keeps >= 2 && j.own_breaks == 0 && j.own_within && lacking(m, at);
    if (!keeps_all && !on_segment) return std::nullopt;
    return j;
  }

  // Last: a marker with no label whose point another marker n holds, where
  // n keeps its distances there too (an arm held still beside the torso
  // point it took) but also has a free fragment of its own that keeps them.
  // Moving n to that fragment and the marker to the point labels one more
  // marker with every distance kept; the closest fit to the template's
  // lengths is done first. Returns whether one was done.
  bool displace_one() {
    const int n_markers = body_.marker_count();
    struct Displacement {
      int m, n;
      size_t held, free;
      double misfit;
    };
    std::optional<Displacement> best;
    std::vector<Sample> held;
    std::vector<Index> cleared;
    for (size_t i = 0; i < ids_.size(); ++i) {
      const auto& all = samples_[i];
      if (static_cast<Index>(all.size()) < opt_.min_frames) continue;
      if (opt_.poll) opt_.poll();
      const int n = label_at(all.front());
      if (n < 0) continue;
      held.clear();
      for (const Sample& x : all)
        if (label_at(x) == n) held.push_back(x);
      if (static_cast<double>(held.size()) < kFreeShare * static_cast<double>(all.size())) continue;
      for (int m = 0; m < n_markers; ++m) {
        if (m == n || !lacking(m, held)) continue;
        cleared.clear();  // n off this fragment while both are judged
        for (const Sample& x : held)
          if (slot(x.k, n) == x.slot) slot(x.k, n) = -1, cleared.push_back(x.k);
        const auto jm = fits(m, held, true);
        const auto jn = jm ? best_fragment(n, false) : std::nullopt;
        for (size_t c = 0; c < cleared.size(); ++c) slot(cleared[c], n) = held[c].slot;
        if (!jn) continue;
        const double misfit = jm->misfit + jn->judgement.misfit;
        if (!best || misfit < best->misfit) best = Displacement{m, n, i, jn->fragment, misfit};
      }
    }
    if (!best) return false;
    const std::int32_t held_id = ids_[best->held];
    const auto [from, to] = span_[best->held];
    for (Index c = from * take_.points; c < (to + 1) * take_.points; ++c)
      if (fragments_[c] == held_id && labels_[c] == best->n) labels_[c] = -1, conf_[c] = 0.0f;
    take_fragment(best->n, ids_[best->free]);
    take_fragment(best->m, held_id);
    return true;
  }

  // Whether marker m has (almost) no label in the frames of these samples.
  bool lacking(int m, const std::vector<Sample>& at) {
    Index labeled = 0;
    for (const Sample& x : at)
      if (slot(x.k, m) >= 0 && ++labeled >= opt_.min_frames) return false;
    return true;
  }

  struct Choice {
    size_t fragment;
    Judgement judgement;
    std::vector<Sample> free;  // the fragment's free samples
  };

  // The fragment chosen for marker m goes instead to a marker with no label
  // in its frames that fits it closer (by any rule, also a marker placed
  // elsewhere than on the template): two markers lost together on one
  // segment (the sternum and an acromion) must not end up with the first
  // one on the other's point.
  int closest_lacking(int m, Choice& choice) {
    std::vector<Sample> now;
    for (int n = 0; n < body_.marker_count(); ++n) {
      if (n == m || !lacking(n, choice.free)) continue;
      auto j = fits(n, choice.free, true);
      if (!j || j->misfit >= choice.judgement.misfit || !better_than_labels(n, choice.free, *j, now)) continue;
      choice.judgement = std::move(*j);
      m = n;
    }
    return m;
  }

  // The free fragment that would be the best marker m (closest to the
  // template's lengths among those that keep their distances), if any.
  // Of all free fragments, ties to the first one.
  std::optional<Choice> best_fragment(int m, bool off_template) {
    std::optional<Choice> best;
    for (size_t i = 0; i < ids_.size(); ++i) prefer(best, m, i, off_template);
    return best;
  }

  // `best` becomes fragment i where i is free and a better marker m than it
  // (a lower misfit, or as low and an earlier fragment).
  void prefer(std::optional<Choice>& best, int m, size_t i, bool off_template) {
    if (!free_enough_[i]) return;
    const auto& free = free_of_[i];
    if (opt_.poll) opt_.poll();
    auto j = fits(m, free, off_template);
    if (!j) return;
    if (best && (j->misfit > best->judgement.misfit || (j->misfit == best->judgement.misfit && i > best->fragment)))
      return;
    if (!better_than_labels(m, free, *j, now_)) return;
    best = Choice{i, std::move(*j), free};
  }

  // Each marker's best_fragment, kept between adoptions. How a fragment fits
  // a marker depends only on the fragment's free samples and, in the frames
  // of those samples, on the marker's own labels and its neighbours': an
  // adoption relabels one or two markers in the frames of the fragment it
  // hands over, so each marker looks again only at the fragments whose free
  // samples changed and, where its neighbourhood was relabeled, at the
  // fragments seen in those frames (all of them when its cached choice is
  // among these). Without this, a poor template (many free fragments, every
  // adoption a scan of all of them for every marker) made the stage take
  // seconds.
  class ChoiceCache {
   public:
    ChoiceCache(RigidFragments& rf, bool off_template)
        : rf_(rf),
          off_(off_template),
          choice_(static_cast<size_t>(rf.body_.marker_count())),
          valid_(choice_.size(), 0) {}

    const std::optional<Choice>& choice(int m) {
      const size_t mi = static_cast<size_t>(m);
      if (!valid_[mi]) {
        choice_[mi] = rf_.best_fragment(m, off_);
        valid_[mi] = 1, seen_[mi] = changed_.size();
        pending_[mi].clear();
        return choice_[mi];
      }
      auto& c = choice_[mi];
      std::vector<size_t>& look = pending_[mi];
      look.insert(look.end(), changed_.begin() + static_cast<long>(seen_[mi]), changed_.end());
      seen_[mi] = changed_.size();
      std::sort(look.begin(), look.end());
      look.erase(std::unique(look.begin(), look.end()), look.end());
      if (c && std::binary_search(look.begin(), look.end(), c->fragment)) c = rf_.best_fragment(m, off_);
      else
        for (size_t i : look) rf_.prefer(c, m, i, off_);
      look.clear();
      return c;
    }
    // Marker m was relabeled in the frames where the fragments `seen` have samples.
    void relabeled(int m, const std::vector<size_t>& seen) {
      for (int d : rf_.dependents_[static_cast<size_t>(m)]) {
        auto& look = pending_[static_cast<size_t>(d)];
        look.insert(look.end(), seen.begin(), seen.end());
      }
    }
    void changed(size_t fragment) { changed_.push_back(fragment); }
    void reset() { std::fill(valid_.begin(), valid_.end(), 0); }

   private:
    RigidFragments& rf_;
    bool off_;
    std::vector<std::optional<Choice>> choice_;
    std::vector<char> valid_;
    std::vector<size_t> seen_ = std::vector<size_t>(choice_.size(), 0);  // changed_ entries already looked at
    std::vector<size_t> changed_;  // fragments whose free samples changed, in order
    std::vector<std::vector<size_t>> pending_ = std::vector<std::vector<size_t>>(choice_.size());  // per marker
  };

  // The fragments with a sample in a sampled frame where fragment i has one.
  std::vector<size_t> seen_with(size_t i) const {
    std::vector<size_t> out;
    for (const Sample& x : samples_[i]) {
      const auto& here = frame_fragments_[static_cast<size_t>(x.k)];
      out.insert(out.end(), here.begin(), here.end());
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // The fragments whose free samples differ from `free_at_` (per fragment and
  // sample: free or not), which then records them as they are, and their
  // free samples (free_of_). Runs after every change of labels.
  template <class Each>
  void changed_fragments(Each&& each) {
    size_t at = 0;
    for (size_t i = 0; i < samples_.size(); ++i) {
      bool changed = false;
      for (const Sample& x : samples_[i]) {
        const char free = label_at(x) < 0 ? 1 : 0;
        if (free_at_[at] != free) free_at_[at] = free, changed = true;
        ++at;
      }
      if (!changed) continue;
      free_of_[i].clear();
      for (const Sample& x : samples_[i])
        if (label_at(x) < 0) free_of_[i].push_back(x);
      const double all = static_cast<double>(samples_[i].size());
      free_enough_[i] = static_cast<Index>(samples_[i].size()) >= opt_.min_frames &&
                        static_cast<double>(free_of_[i].size()) >= kFreeShare * all;
      each(i);
    }
  }

  static double total_misfit(const Judgement& a, const Judgement& b) {
    const int n = a.keeps + a.breaks + b.keeps + b.breaks;
    return n == 0 ? 0.0 : (a.misfit * (a.keeps + a.breaks) + b.misfit * (b.keeps + b.breaks)) / n;
  }

  // When marker m is about to take the free fragment X, a mate n of m may be
  // the marker X belongs to, with m's own point under n's label (a foot's
  // labels turned round: the heel point carrying the ankle's label, which
  // keeps its distances up the shank as well as the ankle point would).
  // Returns the mate whose exchange fits better: n on X and m on n's point,
  // when both then keep every distance they are judged on and the pair fits
  // the template's lengths closer than m on X beside n where it is; else -1.
  int exchange_mate(int m, const std::vector<Sample>& x) {
    int best = -1;
    double best_gain = 0.0;
    std::vector<Sample> y;
    std::vector<std::pair<Index, Index>> saved;  // (slot of m, slot of n) per sample of x
    std::vector<int> seen;
    for (const Neighbour& nb : body_.neighbours()[static_cast<size_t>(m)]) {
      const int n = nb.marker;
      if (std::find(seen.begin(), seen.end(), n) != seen.end()) continue;
      seen.push_back(n);
      y.clear();
      for (const Sample& p : x) {
        const Index s = slot(p.k, n);
        if (s >= 0 && s != p.slot) y.push_back({p.k, s});
      }
      if (static_cast<Index>(y.size()) < opt_.min_frames) continue;
      saved.clear();
      for (const Sample& p : x) saved.push_back({slot(p.k, m), slot(p.k, n)});
      for (const Sample& p : x) slot(p.k, m) = p.slot;  // m on X, n where it is
      const Judgement keep_m = judge(m, x), keep_n = judge(n, y);
      for (const Sample& p : x) slot(p.k, m) = -1, slot(p.k, n) = p.slot;  // n on X ...
      for (const Sample& q : y) slot(q.k, m) = q.slot;  // ... m on n's point
      const Judgement swap_n = judge(n, x), swap_m = judge(m, y);
      for (size_t i = 0; i < x.size(); ++i) slot(x[i].k, m) = saved[i].first, slot(x[i].k, n) = saved[i].second;
      const bool swap_keeps = swap_n.keeps > 0 && swap_m.keeps > 0 && swap_n.breaks == 0 && swap_m.breaks == 0 &&
                              swap_n.in_range && swap_m.in_range;
      if (!swap_keeps) continue;
      const double gain = keep_n.breaks > 0 ? 1.0 : total_misfit(keep_m, keep_n) - total_misfit(swap_m, swap_n);
      if (gain > best_gain) best_gain = gain, best = n;
    }
    return best;
  }

  // The exchange exchange_mate found: in every frame of fragment `id`, mate
  // n takes its free point and m takes the point n had.
  void exchange_through(int m, int n, std::int32_t id) {
    const auto [from, to] = span_[index_of(id)];
    for (Index f = from; f <= to; ++f) {
      Index mine = -1, theirs = -1;
      const Index row = f * take_.points;
      for (Index s = 0; s < take_.points; ++s) {
        if (fragments_[row + s] == id && labels_[row + s] < 0 && take_.present(f, s)) mine = s;
        if (labels_[row + s] == n) theirs = s;
      }
      if (mine < 0) continue;
      for (Index s = 0; s < take_.points; ++s)
        if (labels_[row + s] == m) labels_[row + s] = -1, conf_[row + s] = 0.0f;
      labels_[row + mine] = n;
      conf_[row + mine] = opt_.confidence;
      if (theirs >= 0) labels_[row + theirs] = m, conf_[row + theirs] = opt_.confidence;
    }
    resample(m);
    resample(n);
  }

  void resample(int m) {
    for (size_t k = 0; k < frames_.size(); ++k) {
      Index& s = slot(static_cast<Index>(k), m);
      s = -1;
      for (Index p = 0; p < take_.points; ++p)
        if (labels_[frames_[k] * take_.points + p] == m) s = p;
    }
  }

  // Marker m on every free point of fragment `id`, and off any other point
  // in those frames.
  void take_fragment(int m, std::int32_t id) {
    const auto [from, to] = span_[index_of(id)];
    for (Index f = from; f <= to; ++f) {
      Index mine = -1;
      const Index row = f * take_.points;
      for (Index s = 0; s < take_.points; ++s)
        if (fragments_[row + s] == id && labels_[row + s] < 0 && take_.present(f, s)) mine = s;
      if (mine < 0) continue;
      for (Index s = 0; s < take_.points; ++s)
        if (labels_[row + s] == m) labels_[row + s] = -1, conf_[row + s] = 0.0f;
      labels_[row + mine] = m;
      conf_[row + mine] = opt_.confidence;
    }
    resample(m);
  }

  const BodyModel& body_;
  const PointFrames& take_;
  const std::int32_t* fragments_;
  const RigidFragmentOptions& opt_;
  std::int32_t* labels_;
  float* conf_;
  std::vector<Index> frames_;
  std::vector<int> depth_;  // per marker: its segment's depth below the root
  std::vector<double> extent_;  // per marker: largest distance between its segment's markers
  std::vector<Index> slot_of_;  // (sampled frame, marker) -> slot or -1
  std::vector<std::int32_t> ids_;  // fragment ids seen in the sampled frames, sorted
  std::vector<std::pair<Index, Index>> span_;  // per fragment: its first and last frame in the take
  std::vector<std::vector<Sample>> samples_;  // per fragment: its sampled points
  // Per marker: itself and the markers that judge it as a neighbour (whose
  // choice changes when its labels do).
  std::vector<std::vector<int>> dependents_;
  std::vector<char> free_at_;  // per fragment and sampled point: free when last looked at (changed_fragments)
  std::vector<std::vector<Sample>> free_of_;  // per fragment: its sampled points no marker holds
  // Per fragment: long enough and free enough to be adopted (most are not: short, or labeled).
  std::vector<char> free_enough_;
  std::vector<std::vector<size_t>> frame_fragments_;  // per sampled frame: the fragments with a sample there
  std::vector<Sample> now_;  // scratch of prefer()
  std::vector<double> distances_;  // scratch of judge()
};

}  // namespace

int adopt_rigid_fragments(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                          const RigidFragmentOptions& options, std::int32_t* labels, float* confidence) {
  if (!fragments || take.frames == 0 || take.points == 0) return 0;
  return RigidFragments(body, take, fragments, options, labels, confidence).run();
}

}  // namespace mocaplabel::robust
