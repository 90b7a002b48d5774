#include "robust/structure_search.hpp"

#include <algorithm>
#include <cmath>

namespace mocaplabel::robust {
namespace {

// Squared normalised error of a distance, or -1 when out of tolerance.
double distance_error(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double length, double tolerance) {
  const double e = ((a - b).norm() - length) / tolerance;
  return std::abs(e) < 1.0 ? e * e : -1.0;
}

struct Search {
  const StructureQuery& q;
  const Eigen::MatrixX3d& points;
  std::vector<std::vector<std::pair<int, double>>> candidates;  // per missing: (point, error vs known)
  std::vector<std::vector<double>> choice;  // per missing, per candidate: extra cost of choosing it
  std::vector<int> chosen, best;
  std::vector<double> err, best_err;
  std::vector<double> extra;  // per missing: choice cost of its chosen candidate
  int best_count = -1;
  double best_total = 0.0;
  int nodes = 0;

  int support(size_t i, const std::vector<int>& pick) const {
    int n = static_cast<int>(q.known[i].size());
    for (size_t j = 0; j < pick.size(); ++j)
      if (j != i && pick[j] >= 0 && q.pair_tolerance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) > 0.0)
        ++n;
    return n;
  }

  void leaf() {
    int count = 0;
    double total = 0.0;
    for (size_t i = 0; i < chosen.size(); ++i) {
      if (chosen[i] < 0) continue;
      if (support(i, chosen) < q.need[i]) return;
      ++count;
      total += err[i] + extra[i];
    }
    if (count > best_count || (count == best_count && total < best_total)) {
      best_count = count;
      best_total = total;
      best = chosen;
      best_err = err;
    }
  }

  void dfs(size_t depth) {
    if (++nodes > q.node_limit) return;
    if (depth == chosen.size()) return leaf();
    for (size_t c = 0; c < candidates[depth].size(); ++c) {
      const auto& [p, e0] = candidates[depth][c];
      bool ok = std::find(chosen.begin(), chosen.begin() + static_cast<long>(depth), p) ==
                chosen.begin() + static_cast<long>(depth);
      double e = e0;
      for (size_t j = 0; j < depth && ok; ++j) {
        const double tol = q.pair_tolerance(static_cast<Eigen::Index>(depth), static_cast<Eigen::Index>(j));
        if (chosen[j] < 0 || tol <= 0.0) continue;
        const double d =
            distance_error(points.row(p).transpose(), points.row(chosen[j]).transpose(),
                           q.pair_length(static_cast<Eigen::Index>(depth), static_cast<Eigen::Index>(j)), tol);
        if (d < 0.0) ok = false;
        else e += d;
      }
      if (!ok) continue;
      chosen[depth] = p;
      err[depth] = e;
      extra[depth] = choice[depth][c];
      dfs(depth + 1);
    }
    chosen[depth] = -1;
    err[depth] = 0.0;
    extra[depth] = 0.0;
    dfs(depth + 1);
  }
};

}  // namespace

StructureMatch search_structure(const StructureQuery& q, const Eigen::MatrixX3d& points) {
  const size_t k = q.known.size();
  StructureMatch out{std::vector<int>(k, -1), std::vector<double>(k, 0.0)};
  if (k == 0) return out;
  Search s{q,
           points,
           std::vector<std::vector<std::pair<int, double>>>(k),
           std::vector<std::vector<double>>(k),
           std::vector<int>(k, -1),
           {},
           std::vector<double>(k, 0.0),
           {},
           std::vector<double>(k, 0.0)};
  for (size_t i = 0; i < k; ++i) {
    for (int p : q.free_points) {
      double e = 0.0;
      bool ok = true;
      for (const auto& c : q.known[i]) {
        const double d = distance_error(points.row(p).transpose(), c.at, c.length, c.tolerance);
        if (d < 0.0) {
          ok = false;
          break;
        }
        e += d;
      }
      if (ok) s.candidates[i].push_back({p, e});
    }
    // Best first, so the node limit cuts the least likely branches.
    std::sort(s.candidates[i].begin(), s.candidates[i].end(),
              [](const auto& x, const auto& y) { return x.second < y.second; });
    s.choice[i].assign(s.candidates[i].size(), 0.0);
    for (size_t c = 0; c < s.candidates[i].size(); ++c)
      for (const auto& con : q.known[i]) {
        if (con.choice_scale <= 0.0) continue;
        const double e =
            ((points.row(s.candidates[i][c].first).transpose() - con.at).norm() - con.length) / con.choice_scale;
        s.choice[i][c] += e * e;
      }
  }
  s.dfs(0);
  if (s.best_count <= 0) return out;
  for (size_t i = 0; i < k; ++i) {
    if (s.best[i] < 0) continue;
    out.point[i] = s.best[i];
    out.quality[i] = std::max(1e-3, 1.0 - s.best_err[i] / std::max(s.support(i, s.best), 1));
  }
  return out;
}

}  // namespace mocaplabel::robust
