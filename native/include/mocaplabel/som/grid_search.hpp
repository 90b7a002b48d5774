// The parameter grid search the paper tunes the SOM with: the error (Eq. 2)
// over (epsilon, sigma, lpm), the surface of the paper's Figure 1.
#pragma once

#include <cstdint>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/core/progress.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "mocaplabel/som/params.hpp"

namespace mocaplabel {

struct SomGrid {
  std::vector<double> epsilons, sigmas, lpms;
  std::vector<double> errors;  // (epsilons, sigmas, lpms) row-major: the take's mean E per triple
  double best_epsilon = 0.0, best_sigma = 0.0, best_lpm = 0.0;  // the triple with the smallest error
};

// Labels the take once per (epsilon, sigma, lpm) triple, with base's
// max_iterations and tolerance, and scores each run with som_error. The best
// triple is the first smallest finite error in row-major order. Throws
// InvalidArgument on empty lists or bad values (as som_label), Cancelled when
// progress (over every frame of every run) asks to stop.
SomGrid som_grid_search(const SkeletonModel& model, const PointFrames& points, const std::vector<double>& epsilons,
                        const std::vector<double>& sigmas, const std::vector<double>& lpms, const SomParams& base,
                        std::uint64_t seed = 0, const ProgressFn& progress = {});

}  // namespace mocaplabel
