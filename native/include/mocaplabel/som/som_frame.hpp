// One frame of the SOM: segment-length preservation, the update rule (Eq. 1)
// and the iteration to convergence.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "mocaplabel/som/params.hpp"
#include "mocaplabel/som/random.hpp"

namespace mocaplabel {

// The model's marker tree in an order where every parent comes before its
// children, so one pass restores every segment length.
struct SomTree {
  std::vector<int> parents;
  std::vector<double> rest_lengths;
  std::vector<int> root_to_leaves;

  explicit SomTree(const SkeletonModel& model);
};

// Pulls every neuron back to its rest distance from its parent neuron, root to
// leaves, along the current direction parent -> neuron (a neuron sitting
// exactly on its parent has no direction and stays). The paper moves the child
// only; with symmetric, parent and child each move half the correction (a
// position-based-dynamics step), so a neuron whose marker is hidden is pulled
// along by its children's neurons instead of pinning them where it was left.
void preserve_segment_lengths(Positions& neurons, const SomTree& tree, bool symmetric = false);

// Index of the neuron nearest to x (the lowest index on a tie).
int nearest_neuron(const Positions& neurons, const Eigen::Vector3d& x);

// Eq. 1 for one presented point x: with b the winner (nearest neuron),
//   m_i += eps_i * (x - m_i) * exp(-|m_b - m_i|^2 / (2 sigma^2)),
// eps_b = epsilon, eps_i = epsilon * lpm for the others; m_b is taken before
// any neuron moves. Returns b.
int present_point(Positions& neurons, const Eigen::Vector3d& x, const SomParams& params);

// Adapts the neurons to one frame's points (rows, metres): each iteration is a
// length-preservation pass followed by the presentation of every point in an
// order shuffled by rng; stops once no neuron moved more than
// params.tolerance during an iteration, or after params.max_iterations.
// Returns the iterations used (0 when cloud is empty: the neurons stay).
int adapt_frame(Positions& neurons, const Positions& cloud, const SomTree& tree, const SomParams& params,
                SplitMix64& rng);

}  // namespace mocaplabel
