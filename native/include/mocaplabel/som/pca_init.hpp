// Initialisation of the SOM's neurons from one frame's point cloud (the
// paper's PCA alignment of the reference model onto the cloud).
#pragma once

#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"

namespace mocaplabel {

// The model's rest positions aligned to cloud (rows = present points, metres):
// both are centred on their geometric medians (robust to stray points and,
// unlike per-coordinate medians, independent of orientation); the model's principal
// axes, ordered by extent (max - min of the projections), are mapped onto the
// cloud's, ordered the same way; the model is scaled per axis to the cloud's
// extents and moved to the cloud's median. Of the axis sign flips that keep
// the mapping a proper rotation, the one whose result fits the cloud best
// wins. Throws InvalidArgument when the cloud is empty or not finite.
// Returns (markers, 3).
Positions som_initialise(const SkeletonModel& model, const Positions& cloud);

// Symmetric mean nearest-neighbour distance between two point sets: the mean
// over a of the distance to the nearest b, plus the same from b to a. Metres.
double mean_nearest_distance(const Positions& a, const Positions& b);

}  // namespace mocaplabel
