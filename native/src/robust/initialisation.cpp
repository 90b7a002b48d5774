#include "robust/initialisation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "robust/assignment.hpp"
#include "robust/rigid_fit.hpp"

namespace mocaplabel::robust {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Limb sizes tried relative to the parent segment's scale (the template's
// first): adult segment proportions differ by up to about a third, so a limb
// of another build is within 1.45 either way of the template's.
const std::vector<double> kLimbScales{1.0, 1.0 / 1.2, 1.2, 1.0 / 1.45, 1.45};
// The size prior at the largest factor, per marker, in gate^2: nearly one
// marker left unmatched, so a size change must catch a point to pay off.
constexpr double kSizePrior = 0.9;
// Limb orientations refined (each a few rounds of assignment and rigid fit)
// after ranking by the nearest-point cost.
constexpr size_t kRefined = 4;

// The points of a frame that can be the body: within `reach` of the
// frame's median point, across and along the up axis. The median stays on
// the body while fewer than half the points are strays, and every marker
// lies within about half the subject's height of the body's middle (the arm
// span is about the height), so `reach` = the template's height keeps every
// marker of a subject up to twice the template's size. All the points when
// fewer than three are that near.
Eigen::MatrixX3d body_points(const Eigen::MatrixX3d& points, const Eigen::Vector3d& up, double reach) {
  Eigen::Vector3d median;
  std::vector<double> v(static_cast<size_t>(points.rows()));
  for (int k = 0; k < 3; ++k) {
    for (Eigen::Index i = 0; i < points.rows(); ++i) v[static_cast<size_t>(i)] = points(i, k);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    median[k] = v[v.size() / 2];
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d d = points.row(i).transpose() - median;
    const double along = d.dot(up);
    if (std::abs(along) <= reach && (d - along * up).norm() <= reach) keep.push_back(i);
  }
  if (keep.size() < 3) return points;
  Eigen::MatrixX3d out(static_cast<Eigen::Index>(keep.size()), 3);
  for (size_t k = 0; k < keep.size(); ++k) out.row(static_cast<Eigen::Index>(k)) = points.row(keep[k]);
  return out;
}

Eigen::MatrixXd squared_distances(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  Eigen::MatrixXd d(a.rows(), b.rows());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.rows(); ++j) d(i, j) = (a.row(i) - b.row(j)).squaredNorm();
  return d;
}

// Mean truncated squared residual of the optimal assignment, over gate^2.
// When even each marker's nearest point (a bound the assignment cannot beat:
// the same terms in the same order, each no larger) costs `beaten` or more,
// that bound is returned without solving the assignment: a caller keeping
// the lowest cost below `beaten` would not take it either way.
double assignment_cost(const Eigen::MatrixX3d& predicted, const Eigen::MatrixX3d& points, double gate,
                       std::vector<int>* assigned, double beaten = std::numeric_limits<double>::infinity()) {
  const double g2 = gate * gate;
  const double per_marker = static_cast<double>(predicted.rows()) * g2;
  const Eigen::MatrixXd d = squared_distances(predicted, points);
  if (!assigned && beaten < std::numeric_limits<double>::infinity()) {
    double bound = 0.0;
    for (Eigen::Index r = 0; r < d.rows(); ++r) bound += d.cols() > 0 ? std::min(g2, d.row(r).minCoeff()) : g2;
    if (bound / per_marker >= beaten) return bound / per_marker;
  }
  double total = 0.0;
  if (assigned) {
    *assigned = solve_assignment(d, g2, &total);
    return total / per_marker;
  }
  // Only the cost is wanted: a point beyond the gate of every marker is never
  // taken, and the assignment is solved without it.
  std::vector<Eigen::Index> reachable;
  for (Eigen::Index c = 0; c < d.cols(); ++c)
    if (d.col(c).minCoeff() < g2) reachable.push_back(c);
  if (static_cast<size_t>(d.cols()) == reachable.size()) {
    solve_assignment(d, g2, &total);
  } else {
    Eigen::MatrixXd near(d.rows(), static_cast<Eigen::Index>(reachable.size()));
    for (size_t k = 0; k < reachable.size(); ++k) near.col(static_cast<Eigen::Index>(k)) = d.col(reachable[k]);
    solve_assignment(near, g2, &total);
  }
  return total / per_marker;
}

// A rigid (or similarity) fit that ignores a few outlying correspondences: a
// marker placed elsewhere on this subject than on the template's (an offset
// marker on the back), or a wrong point taken while the pose is still rough,
// would otherwise pull the whole fit and every label after it. The worst
// pair beyond `gate` is dropped and the rest refitted, at most a quarter of
// the pairs and never below three; rows from `keep_from` on (a joint pivot)
// are never dropped.
RigidTransform fit_trimmed(const Eigen::MatrixX3d& src, const Eigen::MatrixX3d& dst, bool with_scale, double gate,
                           Eigen::Index keep_from) {
  std::vector<double> weight(static_cast<size_t>(src.rows()), 1.0);
  RigidTransform t = fit_rigid(src, dst, weight, with_scale);
  const Eigen::Index max_drop = std::min<Eigen::Index>(src.rows() / 4, src.rows() - 3);
  for (Eigen::Index dropped = 0; dropped < max_drop; ++dropped) {
    Eigen::Index worst = -1;
    double worst_r = gate * gate;
    for (Eigen::Index i = 0; i < std::min(keep_from, src.rows()); ++i) {
      if (weight[static_cast<size_t>(i)] == 0.0) continue;
      const double r = (t.apply(src.row(i).transpose()) - dst.row(i).transpose()).squaredNorm();
      if (r > worst_r) worst_r = r, worst = i;
    }
    if (worst < 0) break;
    weight[static_cast<size_t>(worst)] = 0.0;
    t = fit_rigid(src, dst, weight, with_scale);
  }
  return t;
}

// A rotation's angle in half-turns (0 to 1).
double half_turns(const Eigen::Matrix3d& rotation) { return Eigen::AngleAxisd(rotation).angle() / kPi; }

Eigen::MatrixX3d place(const Eigen::MatrixX3d& shape, const Eigen::Matrix3d& r, const Eigen::Vector3d& at) {
  Eigen::MatrixX3d out = shape * r.transpose();
  out.rowwise() += at.transpose();
  return out;
}

// Orientations tried for a limb about its joint: identity plus rotations of
// 30..180 degrees about 32 axes spread over the sphere (about 30 degrees apart),
// each with its angle in half-turns (what the turn prior weighs, computed once).
struct LimbRotations {
  std::vector<Eigen::Matrix3d> rotations;
  std::vector<double> half_turns;
};

const LimbRotations& limb_rotations() {
  static const LimbRotations limb = [] {
    LimbRotations l;
    l.rotations.push_back(Eigen::Matrix3d::Identity());
    const int axes = 32;
    for (int i = 0; i < axes; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / axes;
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double phi = i * kPi * (3.0 - std::sqrt(5.0));
      const Eigen::Vector3d axis(rho * std::cos(phi), rho * std::sin(phi), z);
      for (int k = 1; k <= 6; ++k) l.rotations.push_back(Eigen::AngleAxisd(k * kPi / 6.0, axis).toRotationMatrix());
    }
    for (const auto& r : l.rotations) l.half_turns.push_back(half_turns(r));
    return l;
  }();
  return limb;
}

// Fits one segment (its own markers, and the joint pivot when it has a
// parent) among the points not yet taken by its ancestors.
class SegmentFitter {
 public:
  SegmentFitter(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& points, double gate)
      : rest_(rest), points_(points), gate_(gate), taken_(static_cast<size_t>(points.rows()), 0) {}

  // The free points whose distance from `centre` is within `slack` of
  // `radius`: the only points a marker held at `radius` from a pivot at
  // `centre` can come within `slack` of, however the segment turns.
  std::vector<Eigen::Index> free_in_shell(const Eigen::Vector3d& centre, double radius, double slack) const {
    std::vector<Eigen::Index> shell;
    for (Eigen::Index p = 0; p < points_.rows(); ++p)
      if (!taken_[static_cast<size_t>(p)] && std::abs((points_.row(p).transpose() - centre).norm() - radius) <= slack)
        shell.push_back(p);
    return shell;
  }

  // Summed truncated squared distance of the predicted markers to their
  // nearest free points, each marker among its candidates (free_in_shell: the
  // other points are beyond its gate and would not lower its term), plus the
  // turn and size priors. The sum only grows marker by marker: it is
  // returned, already `beaten` or more, from the first marker where it is.
  double nearest_cost(const RigidTransform& pose, const std::vector<int>& own,
                      const std::vector<std::vector<Eigen::Index>>& candidates, double turn_prior, double size_prior,
                      double beaten) const {
    const double g2 = gate_ * gate_;
    double total = 0.0;
    for (size_t i = 0; i < own.size(); ++i) {
      const Eigen::Vector3d x = pose.apply(rest_.row(own[i]).transpose());
      double best = g2;
      for (Eigen::Index p : candidates[i]) best = std::min(best, (points_.row(p).transpose() - x).squaredNorm());
      total += best;
      if (total + turn_prior + size_prior >= beaten) break;
    }
    return total + turn_prior + size_prior;
  }

  // Optimal assignment of the segment's markers to free points; returns its cost.
  double assign(const RigidTransform& pose, const std::vector<int>& own, double gate, std::vector<int>& rows) const {
    std::vector<int> free;
    for (Eigen::Index p = 0; p < points_.rows(); ++p)
      if (!taken_[static_cast<size_t>(p)]) free.push_back(static_cast<int>(p));
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(own.size()), static_cast<Eigen::Index>(free.size()));
    for (size_t i = 0; i < own.size(); ++i) {
      const Eigen::Vector3d x = pose.apply(rest_.row(own[i]).transpose());
      for (size_t j = 0; j < free.size(); ++j)
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            (points_.row(free[j]).transpose() - x).squaredNorm();
    }
    double total = 0.0;
    const auto a = solve_assignment(cost, gate * gate, &total);
    rows.assign(own.size(), -1);
    for (size_t i = 0; i < own.size(); ++i)
      if (a[i] >= 0) rows[i] = free[static_cast<size_t>(a[i])];
    return total;
  }

  // A few rounds of assign + rigid refit (the pose's scale fixed), the pivot held as a
  // fixed correspondence.
  RigidTransform refine(RigidTransform pose, const std::vector<int>& own, int pivot_marker,
                        const Eigen::Vector3d* pivot, double* cost) const {
    const double scale = pose.scale;
    std::vector<int> rows, fitted;
    for (int it = 0; it < 4; ++it) {
      assign(pose, own, 2.0 * gate_, rows);
      // The points the pose was fitted to: the fit would give the same pose.
      if (rows == fitted) break;
      fitted = rows;
      std::vector<Eigen::Vector3d> src, dst;
      for (size_t i = 0; i < own.size(); ++i)
        if (rows[i] >= 0)
          src.push_back(scale * rest_.row(own[i]).transpose()), dst.push_back(points_.row(rows[i]).transpose());
      if (pivot) src.push_back(scale * rest_.row(pivot_marker).transpose()), dst.push_back(*pivot);
      if (src.size() < 3) break;
      Eigen::MatrixX3d a(static_cast<Eigen::Index>(src.size()), 3), b(a.rows(), 3);
      for (size_t i = 0; i < src.size(); ++i)
        a.row(static_cast<Eigen::Index>(i)) = src[i], b.row(static_cast<Eigen::Index>(i)) = dst[i];
      // Scale fixed: the similarity fit would shrink a small set onto a wrong point.
      RigidTransform t = fit_trimmed(a, b, false, gate_, a.rows() - (pivot ? 1 : 0));
      t.scale = scale;
      pose = t;
    }
    *cost = assign(pose, own, gate_, rows);
    // The segment must stay on its joint: the parent's marker counts like one of its own.
    if (pivot)
      *cost += std::min(gate_ * gate_, (pose.apply(rest_.row(pivot_marker).transpose()) - *pivot).squaredNorm());
    return pose;
  }

  void take(const std::vector<int>& rows) {
    for (int r : rows)
      if (r >= 0) taken_[static_cast<size_t>(r)] = 1;
  }

 private:
  const Eigen::MatrixX3d& rest_;
  const Eigen::MatrixX3d& points_;
  double gate_;
  std::vector<char> taken_;
};

// Poses every segment in parent-first order: the trunk from the whole-body
// fit, each limb by trying orientations about its joint, so bent arms and
// legs in stride are found although the template stands straight.
Eigen::MatrixX3d fit_segments(const BodyModel& body, const RigidTransform& whole, const Eigen::MatrixX3d& points,
                              double gate) {
  const auto& rest = body.rest();
  const auto& sets = body.fit_sets();
  const auto& set_of = body.fit_set_of_marker();
  SegmentFitter fitter(rest, points, gate);
  std::vector<RigidTransform> pose(sets.size(), whole);
  std::vector<int> point_of(static_cast<size_t>(rest.rows()), -1);
  Eigen::MatrixX3d pred(rest.rows(), 3);
  for (Eigen::Index m = 0; m < rest.rows(); ++m) pred.row(m) = whole.apply(rest.row(m).transpose()).transpose();
  for (size_t f = 0; f < sets.size(); ++f) {
    const auto& set = sets[f];
    const std::vector<int> own(set.markers.begin(), set.markers.begin() + set.own);
    double cost = 0.0;
    if (static_cast<int>(set.markers.size()) == set.own) {
      pose[f] = fitter.refine(whole, own, -1, nullptr, &cost);
    } else {
      const int link_marker = set.markers.back();
      const int parent_set = set_of[link_marker];
      const RigidTransform parent = parent_set >= 0 ? pose[parent_set] : whole;
      const Eigen::Vector3d link = point_of[link_marker] >= 0
                                       ? Eigen::Vector3d(points.row(point_of[link_marker]).transpose())
                                       : parent.apply(rest.row(link_marker).transpose());
      // Rank the orientations by a cheap nearest-point cost, refine the best few.
      // A mild prior for small turns from the template's pose keeps a segment
      // from taking a neighbour's points when both fit (the head swung onto
      // the arm about a shoulder marker): a half-turn costs half a gate^2 per
      // marker, less than one marker left unmatched.
      const double g2 = gate * gate;
      auto turn_cost = [&](double angle) { return 0.5 * g2 * angle * angle * static_cast<double>(own.size()); };
      // A limb of another build is longer or shorter than the template's:
      // its own scale about the joint is tried within human proportions,
      // with a prior like the turn's so the template's size wins a tie.
      auto size_cost = [&](double k) {
        const double x = std::log(k) / std::log(kLimbScales.back());
        return kSizePrior * g2 * x * x * static_cast<double>(own.size());
      };
      // One marker about a joint can reach any point in a shell once its
      // length is free: only a limb with two or more markers gets a scale.
      const size_t sizes = own.size() >= 2 ? kLimbScales.size() : 1;
      std::vector<double> size_costs(sizes);
      for (size_t k = 0; k < sizes; ++k) size_costs[k] = size_cost(kLimbScales[k]);
      const auto& rotations = limb_rotations().rotations;
      const auto& turns = limb_rotations().half_turns;
      std::vector<Eigen::Matrix3d> turned(rotations.size());
      for (size_t r = 0; r < rotations.size(); ++r) turned[r] = rotations[r] * parent.rotation;
      double best = std::numeric_limits<double>::infinity();
      // The limb turned about `pivot`, where its marker `pivot_marker` is
      // held; `extra` adds what a pose costs beyond its own markers and the pivot.
      auto fit_about = [&](int pivot_marker, const Eigen::Vector3d& pivot, const auto& extra) {
        struct Candidate {
          double cost;
          size_t rotation, size;
          // Ties in the order tried.
          bool operator<(const Candidate& o) const {
            return cost != o.cost ? cost < o.cost : size != o.size ? size < o.size : rotation < o.rotation;
          }
        };
        std::vector<Candidate> ranked;
        auto posed = [&](size_t r, size_t k) {
          RigidTransform t = parent;
          t.rotation = turned[r];
          t.scale = parent.scale * kLimbScales[k];
          t.translation = pivot - t.scale * (t.rotation * rest.row(pivot_marker).transpose());
          return t;
        };
        // Turned about the pivot, a marker stays at its template distance from
        // it times the scale, so only points at about that distance from the
        // pivot can be within its gate (a millimetre spare for rounding).
        std::vector<std::vector<Eigen::Index>> candidates(own.size());
        for (size_t k = 0; k < sizes; ++k) {
          for (size_t i = 0; i < own.size(); ++i) {
            const double radius = parent.scale * kLimbScales[k] * (rest.row(own[i]) - rest.row(pivot_marker)).norm();
            candidates[i] = fitter.free_in_shell(pivot, radius, gate + 1e-3);
          }
          // Only the best kRefined are kept: an orientation whose priors, or
          // whose priors and first markers, already cost the kRefined-th best
          // so far or more is not ranked on (the same best, ties included).
          for (size_t r = 0; r < rotations.size(); ++r) {
            const double beaten =
                ranked.size() < kRefined ? std::numeric_limits<double>::infinity() : ranked.back().cost;
            const double turn = turn_cost(turns[r]);
            if (turn + size_costs[k] >= beaten) continue;
            const Candidate c{fitter.nearest_cost(posed(r, k), own, candidates, turn, size_costs[k], beaten), r, k};
            if (c.cost >= beaten) continue;
            ranked.insert(std::upper_bound(ranked.begin(), ranked.end(), c), c);
            if (ranked.size() > kRefined) ranked.pop_back();
          }
        }
        for (const Candidate& kept : ranked) {
          double c = 0.0;
          RigidTransform t = fitter.refine(posed(kept.rotation, kept.size), own, pivot_marker, &pivot, &c);
          c += turn_cost(half_turns(t.rotation * parent.rotation.transpose())) + size_costs[kept.size] + extra(t);
          if (c < best) best = c, pose[f] = t;
        }
      };
      // Turned about the link (the parent's marker nearest the limb), the
      // limb keeps every distance to it, as if the joint were at the link.
      fit_about(link_marker, link, [](const RigidTransform&) { return 0.0; });
      // Far from the template's pose (an arm hanging that the template holds
      // out, a thigh flexed) those distances change by more than the gate and
      // the far markers are out of reach: where that leaves as much as a
      // marker unmatched, the limb is also turned about its own marker
      // nearest the link (its anchor), held where the parent's pose puts it,
      // and the link counts like one of its markers, so this pose wins only
      // by matching more of them. Not for a limb of one marker: turned about
      // itself it stays where the parent puts it.
      if (best >= g2 && own.size() >= 2) {
        const Eigen::Vector3d at =
            link + parent.scale * (parent.rotation * (rest.row(set.anchor) - rest.row(link_marker)).transpose());
        fit_about(set.anchor, at, [&](const RigidTransform& t) {
          return std::min(g2, (t.apply(rest.row(link_marker).transpose()) - link).squaredNorm());
        });
      }
    }
    std::vector<int> rows;
    fitter.assign(pose[f], own, gate, rows);
    fitter.take(rows);
    for (size_t i = 0; i < own.size(); ++i) {
      point_of[static_cast<size_t>(own[i])] = rows[i];
      pred.row(own[i]) = pose[f].apply(rest.row(own[i]).transpose()).transpose();
    }
  }
  return pred;
}

// Sum of squared residuals of the rigid fit of a fit set's reference shape
// to its assigned points (scale free), over the assigned rows only.
double shape_residual(const BodyModel& body, const FitSet& set, const Eigen::MatrixX3d& points,
                      const std::vector<int>& assigned) {
  std::vector<int> rows;  // own markers only: the parent's marker moves with the joint
  for (size_t i = 0; i < static_cast<size_t>(set.own); ++i)
    if (assigned[static_cast<size_t>(set.markers[i])] >= 0) rows.push_back(static_cast<int>(i));
  if (rows.size() < 3) return 0.0;
  Eigen::MatrixX3d src(static_cast<Eigen::Index>(rows.size()), 3), dst(src.rows(), 3);
  for (size_t k = 0; k < rows.size(); ++k) {
    src.row(static_cast<Eigen::Index>(k)) = body.rest().row(set.markers[static_cast<size_t>(rows[k])]);
    dst.row(static_cast<Eigen::Index>(k)) =
        points.row(assigned[static_cast<size_t>(set.markers[static_cast<size_t>(rows[k])])]);
  }
  const RigidTransform t = fit_rigid(src, dst, {}, true);
  double r = 0.0;
  for (Eigen::Index k = 0; k < src.rows(); ++k)
    r += (t.apply(src.row(k).transpose()) - dst.row(k).transpose()).squaredNorm();
  return r;
}

// How well the labels fit the body: per marker, the residual of its
// segment's rigid fit to the assigned points (or of its prediction where the
// segment has too few), truncated at the gate; unassigned markers count 1.
// Unlike the assignment cost this sees exchanged and misplaced markers.
double structure_cost(const BodyModel& body, const Eigen::MatrixX3d& points, const std::vector<int>& assigned,
                      const Eigen::MatrixX3d& pred, double gate) {
  const double g2 = gate * gate;
  double total = 0.0;
  for (const auto& set : body.fit_sets()) {
    std::vector<int> rows;
    for (size_t i = 0; i < set.markers.size(); ++i)
      if (assigned[static_cast<size_t>(set.markers[i])] >= 0) rows.push_back(static_cast<int>(i));
    RigidTransform t;
    const bool fitted = rows.size() >= 3;
    if (fitted) {
      Eigen::MatrixX3d src(static_cast<Eigen::Index>(rows.size()), 3), dst(src.rows(), 3);
      for (size_t k = 0; k < rows.size(); ++k) {
        const int m = set.markers[static_cast<size_t>(rows[k])];
        src.row(static_cast<Eigen::Index>(k)) = body.rest().row(m);
        dst.row(static_cast<Eigen::Index>(k)) = points.row(assigned[static_cast<size_t>(m)]);
      }
      t = fit_rigid(src, dst, {}, true);
    }
    for (int i = 0; i < set.own; ++i) {
      const int m = set.markers[static_cast<size_t>(i)];
      const int p = assigned[static_cast<size_t>(m)];
      if (p < 0) {
        total += 1.0;
        continue;
      }
      const Eigen::Vector3d at =
          fitted ? t.apply(body.rest().row(m).transpose()) : Eigen::Vector3d(pred.row(m).transpose());
      total += std::min(1.0, (points.row(p).transpose() - at).squaredNorm() / g2);
    }
  }
  return total / static_cast<double>(std::max<Eigen::Index>(1, body.rest().rows()));
}

// Nearest-prediction assignment can settle on a segment's mirror image (two
// of its markers exchanged); a rigid fit tells the two apart, so keep
// exchanging pairs while that lowers the segment's shape residual.
void unswap_mirrored_pairs(const BodyModel& body, const Eigen::MatrixX3d& points, std::vector<int>& assigned) {
  for (const auto& set : body.fit_sets()) {
    // Smaller sets are left to the take-level checks (chirality_check,
    // chain_check), which vote over many frames instead of trusting one.
    if (set.own < 4) continue;
    for (int round = 0; round < 3; ++round) {
      const double now = shape_residual(body, set, points, assigned);
      double best = now;
      int best_a = -1, best_b = -1;
      for (int i = 0; i < set.own; ++i)
        for (int j = i + 1; j < set.own; ++j) {
          const int a = set.markers[static_cast<size_t>(i)], b = set.markers[static_cast<size_t>(j)];
          std::swap(assigned[static_cast<size_t>(a)], assigned[static_cast<size_t>(b)]);
          const double r = shape_residual(body, set, points, assigned);
          std::swap(assigned[static_cast<size_t>(a)], assigned[static_cast<size_t>(b)]);
          if (r < best) best = r, best_a = a, best_b = b;
        }
      // Only a clear improvement: noise alone must not exchange labels.
      if (best_a < 0 || best > 0.5 * now) break;
      std::swap(assigned[static_cast<size_t>(best_a)], assigned[static_cast<size_t>(best_b)]);
    }
  }
}

}  // namespace

double labels_structure_cost(const BodyModel& body, const FramePoints& fp, const std::int32_t* row,
                             const Eigen::MatrixX3d& pred, double gate) {
  const int n_markers = body.marker_count();
  std::vector<int> assigned(static_cast<size_t>(n_markers), -1);
  for (size_t r = 0; r < fp.slots.size(); ++r) {
    const std::int32_t m = row[fp.slots[r]];
    if (m >= 0 && m < n_markers) assigned[static_cast<size_t>(m)] = static_cast<int>(r);
  }
  return structure_cost(body, fp.xyz, assigned, pred, gate);
}

double search_yaw(const Eigen::MatrixX3d& upright_template, const Eigen::MatrixX3d& points, const Eigen::Vector3d& up,
                  double gate, double* cost) {
  const Eigen::Vector3d centre = points.colwise().mean().transpose();
  // A turn is only taken below the best so far: one whose bound reaches it is not solved.
  auto cost_at = [&](double yaw, double beaten) {
    const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, up).toRotationMatrix();
    return assignment_cost(place(upright_template, r, centre), points, gate, nullptr, beaten);
  };
  // A 15 degree grid cannot step over the basin of a body-sized template;
  // halving steps then settle to about a degree.
  double step = kPi / 12.0;
  double best_yaw = 0.0, best = cost_at(0.0, std::numeric_limits<double>::infinity());
  for (int k = 1; k < 24; ++k) {
    const double c = cost_at(k * step, best);
    if (c < best) best = c, best_yaw = k * step;
  }
  for (int round = 0; round < 4; ++round) {
    step *= 0.5;
    for (double yaw : {best_yaw - step, best_yaw + step}) {
      const double c = cost_at(yaw, best);
      if (c < best) best = c, best_yaw = yaw;
    }
  }
  if (cost) *cost = best;
  return best_yaw;
}

// Where the body's long axis may lie: along the take's up (a body standing,
// walking, jumping) or along one of the principal axes of its points (a body
// lying, rolling, upside down or in a cartwheel lies along one of them). Axes
// within kSameAxisDegrees of one already listed are not tried again.
constexpr double kSameAxisDegrees = 20.0;
std::vector<Eigen::Vector3d> long_axis_candidates(const Eigen::MatrixX3d& near, const Eigen::Vector3d& up) {
  std::vector<Eigen::Vector3d> axes{up.normalized()};
  if (near.rows() < 3) return axes;
  const Eigen::MatrixX3d centred = near.rowwise() - near.colwise().mean();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(centred.transpose() * centred);
  const double same = std::cos(kSameAxisDegrees * kPi / 180.0);
  for (int k = 2; k >= 0; --k) {
    const Eigen::Vector3d v = eig.eigenvectors().col(k).normalized();
    bool known = false;
    for (const auto& a : axes) known = known || std::abs(v.dot(a)) > same;
    if (!known) axes.push_back(v);
  }
  return axes;
}

InitResult initialise_frame(const BodyModel& body, const Eigen::MatrixX3d& points, const Eigen::Vector3d& up,
                            double gate) {
  InitResult out;
  const Eigen::Index n_markers = body.rest().rows();
  out.point_of_marker.assign(static_cast<size_t>(n_markers), -1);
  out.fitted = Eigen::MatrixX3d::Zero(n_markers, 3);
  if (points.rows() < 3) return out;

  // The heading is searched with the trunk only (limbs may be anywhere) and
  // a gate three times wider than the final one (the pose is not known yet).
  const auto& trunk = body.trunk_markers();
  Eigen::MatrixX3d trunk_rest(static_cast<Eigen::Index>(trunk.size()), 3);
  for (size_t i = 0; i < trunk.size(); ++i) trunk_rest.row(static_cast<Eigen::Index>(i)) = body.rest().row(trunk[i]);
  const Eigen::RowVector3d rest_mean = body.rest().colwise().mean();
  const Eigen::MatrixX3d centred = trunk_rest.rowwise() - rest_mean;
  const double coarse_gate = 3.0 * gate;
  // Size and place from the body's points only: a reflection metres away
  // would stretch the extent and pull the centre off the body.
  const Eigen::MatrixX3d near = body_points(points, up, body.height());
  const Eigen::Vector3d centre = near.colwise().mean().transpose();

  // The template's long axis along each candidate axis, both ways round, sized
  // by the points' extent along it and turned about it: the lowest cost wins,
  // whatever way up the body is.
  double best = 2.0, scale = 1.0;  // scale: by the winning axis's extent
  RigidTransform whole;
  for (const Eigen::Vector3d& axis : long_axis_candidates(near, up)) {
    const Eigen::VectorXd along = near * axis;
    const double extent_scale = std::clamp((along.maxCoeff() - along.minCoeff()) / body.height(), 0.5, 2.0);
    for (double sign : {1.0, -1.0}) {
      const Eigen::Matrix3d aligned =
          Eigen::Quaterniond::FromTwoVectors(sign * body.long_axis(), axis).toRotationMatrix();
      for (double s : {extent_scale * 0.95, extent_scale * 1.05}) {
        const Eigen::MatrixX3d shape = s * (centred * aligned.transpose());
        double c = 1.0;
        const double turn = search_yaw(shape, points, axis, coarse_gate * s, &c);
        if (c < best) {
          best = c;
          whole.rotation = Eigen::AngleAxisd(turn, axis).toRotationMatrix() * aligned;
          whole.scale = s;
          whole.translation = centre - s * (whole.rotation * rest_mean.transpose());
          scale = extent_scale;
        }
      }
    }
  }

  // Settle the whole body (rigid + scale) on the points a few times, then
  // pose segment by segment.
  std::vector<int> assigned(static_cast<size_t>(n_markers), -1);
  Eigen::MatrixX3d pred(n_markers, 3);
  for (int it = 0; it < 4; ++it) {
    Eigen::MatrixX3d trunk_pred(trunk_rest.rows(), 3);
    for (Eigen::Index i = 0; i < trunk_rest.rows(); ++i)
      trunk_pred.row(i) = whole.apply(trunk_rest.row(i).transpose()).transpose();
    assignment_cost(trunk_pred, points, (it < 2 ? coarse_gate : 2.0 * gate) * whole.scale, &assigned);
    std::vector<int> rows;
    for (size_t i = 0; i < trunk.size(); ++i)
      if (assigned[i] >= 0) rows.push_back(static_cast<int>(i));
    if (rows.size() < 3) break;
    Eigen::MatrixX3d src(static_cast<Eigen::Index>(rows.size()), 3), dst(src.rows(), 3);
    for (size_t i = 0; i < rows.size(); ++i) {
      src.row(static_cast<Eigen::Index>(i)) = trunk_rest.row(rows[i]);
      dst.row(static_cast<Eigen::Index>(i)) = points.row(assigned[static_cast<size_t>(rows[i])]);
    }
    RigidTransform t = fit_trimmed(src, dst, true, 2.0 * gate * whole.scale, src.rows());
    if (t.scale > 0.8 * scale && t.scale < 1.25 * scale) whole = t;
  }
  const double final_gate = gate * whole.scale;
  pred = fit_segments(body, whole, points, final_gate);
  assignment_cost(pred, points, final_gate, &assigned);
  unswap_mirrored_pairs(body, points, assigned);
  out.cost = structure_cost(body, points, assigned, pred, final_gate);
  out.point_of_marker = assigned;
  out.fitted = pred;
  out.scale = whole.scale;
  for (int a : assigned) out.assigned += a >= 0 ? 1 : 0;
  return out;
}

}  // namespace mocaplabel::robust
