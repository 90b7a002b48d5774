#include "mocaplabel/robust/structure_search.hpp"

#include <algorithm>
#include <cmath>

namespace mocaplabel::robust {
namespace {

struct Search {
  const StructureQuery& q;
  const Eigen::MatrixX3d& points;
  std::vector<std::vector<std::pair<int, double>>> candidates;  // per missing: (point, error vs known)
  std::vector<int> chosen, best;
  std::vector<double> err, best_err;
  int best_count = -1;
  double best_total = 0.0;
  int nodes = 0;
  int need = 2;

  double tolerance(int a, int b) const {
    const double l = (*q.lengths)(a, b);
    const double slack = (a == q.borrowed || b == q.borrowed) ? 3.0 * q.slack : q.slack;
    return q.tolerance + slack * l;
  }

  // Squared normalised error of a distance, or a negative value when out of tolerance.
  double distance_error(int a, const Eigen::Vector3d& pa, int b, const Eigen::Vector3d& pb) const {
    const double e = ((pa - pb).norm() - (*q.lengths)(a, b)) / tolerance(a, b);
    return std::abs(e) < 1.0 ? e * e : -1.0;
  }

  void leaf() {
    const size_t k = q.missing.size();
    int count = 0;
    double total = 0.0;
    for (size_t i = 0; i < k; ++i) {
      if (chosen[i] < 0) continue;
      int others = 0;
      for (size_t j = 0; j < k; ++j) others += (j != i && chosen[j] >= 0) ? 1 : 0;
      if (static_cast<int>(q.known.size()) + others < need) return;  // too little support
      ++count;
      total += err[i];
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
    if (depth == q.missing.size()) return leaf();
    const int a = q.missing[depth];
    for (const auto& [p, e0] : candidates[depth]) {
      if (std::find(chosen.begin(), chosen.begin() + static_cast<long>(depth), p) != chosen.begin() + static_cast<long>(depth))
        continue;
      double e = e0;
      bool ok = true;
      for (size_t j = 0; j < depth && ok; ++j) {
        if (chosen[j] < 0) continue;
        const double d = distance_error(a, points.row(p).transpose(), q.missing[j], points.row(chosen[j]).transpose());
        if (d < 0.0) ok = false;
        else e += d;
      }
      if (!ok) continue;
      chosen[depth] = p;
      err[depth] = e;
      dfs(depth + 1);
    }
    chosen[depth] = -1;
    err[depth] = 0.0;
    dfs(depth + 1);
  }
};

}  // namespace

StructureMatch search_structure(const StructureQuery& q, const Eigen::MatrixX3d& points) {
  const size_t k = q.missing.size();
  StructureMatch out{std::vector<int>(k, -1), std::vector<double>(k, 0.0)};
  if (k == 0 || !q.lengths) return out;
  Search s{q, points, {}, std::vector<int>(k, -1), {}, std::vector<double>(k, 0.0), {}};
  s.need = std::min<int>(2, static_cast<int>(q.lengths->rows()) - 1);
  s.candidates.resize(k);
  for (size_t i = 0; i < k; ++i) {
    for (int p : q.free_points) {
      double e = 0.0;
      bool ok = true;
      for (const auto& kn : q.known) {
        const double d = s.distance_error(q.missing[i], points.row(p).transpose(), kn.index, kn.position);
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
  }
  s.dfs(0);
  if (s.best_count <= 0) return out;
  for (size_t i = 0; i < k; ++i) {
    if (s.best[i] < 0) continue;
    int constraints = static_cast<int>(q.known.size());
    for (size_t j = 0; j < k; ++j) constraints += (j != i && s.best[j] >= 0) ? 1 : 0;
    out.point[i] = s.best[i];
    out.quality[i] = std::max(1e-3, 1.0 - s.best_err[i] / std::max(constraints, 1));
  }
  return out;
}

}  // namespace mocaplabel::robust
