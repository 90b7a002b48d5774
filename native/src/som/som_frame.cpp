#include "mocaplabel/som/som_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mocaplabel {

SomTree::SomTree(const SkeletonModel& model) : parents(model.marker_parents()), rest_lengths(model.rest_lengths()) {
  // Sorting by depth puts every parent before its children.
  const int n = static_cast<int>(parents.size());
  std::vector<int> depth(n, 0);
  for (int m = 0; m < n; ++m)
    for (int p = parents[m]; p >= 0; p = parents[p]) ++depth[m];
  root_to_leaves.resize(n);
  std::iota(root_to_leaves.begin(), root_to_leaves.end(), 0);
  std::stable_sort(root_to_leaves.begin(), root_to_leaves.end(), [&](int a, int b) { return depth[a] < depth[b]; });
}

void preserve_segment_lengths(Positions& neurons, const SomTree& tree, bool symmetric) {
  for (int m : tree.root_to_leaves) {
    const int p = tree.parents[m];
    if (p < 0) continue;
    const Eigen::RowVector3d along = neurons.row(m) - neurons.row(p);
    const double length = along.norm();
    if (!(length > 0.0)) continue;
    if (!symmetric) {
      neurons.row(m) = neurons.row(p) + along * (tree.rest_lengths[m] / length);
      continue;
    }
    const Eigen::RowVector3d half = 0.5 * (length - tree.rest_lengths[m]) / length * along;
    neurons.row(m) -= half;
    neurons.row(p) += half;
  }
}

int nearest_neuron(const Positions& neurons, const Eigen::Vector3d& x) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < neurons.rows(); ++i) {
    const double d = (neurons.row(i) - x.transpose()).squaredNorm();
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

int present_point(Positions& neurons, const Eigen::Vector3d& x, const SomParams& params) {
  const int b = nearest_neuron(neurons, x);
  const Eigen::RowVector3d winner = neurons.row(b);
  const double two_sigma2 = 2.0 * params.sigma * params.sigma;
  const double others = params.epsilon * params.lpm;
  for (Index i = 0; i < neurons.rows(); ++i) {
    const double h = std::exp(-(winner - neurons.row(i)).squaredNorm() / two_sigma2);
    const double rate = (i == b ? params.epsilon : others) * h;
    neurons.row(i) += rate * (x.transpose() - neurons.row(i));
  }
  return b;
}

int adapt_frame(Positions& neurons, const Positions& cloud, const SomTree& tree, const SomParams& params,
                SplitMix64& rng) {
  if (cloud.rows() == 0) return 0;
  std::vector<Index> order(static_cast<size_t>(cloud.rows()));
  for (int iteration = 1; iteration <= params.max_iterations; ++iteration) {
    const Positions before = neurons;
    preserve_segment_lengths(neurons, tree, params.symmetric_lengths);
    // Every iteration shuffles the points afresh, starting from slot order.
    std::iota(order.begin(), order.end(), Index{0});
    shuffle(order, rng);
    for (Index k : order) present_point(neurons, cloud.row(k).transpose(), params);
    const double moved = (neurons - before).rowwise().norm().maxCoeff();
    if (moved < params.tolerance) return iteration;
  }
  return params.max_iterations;
}

}  // namespace mocaplabel
