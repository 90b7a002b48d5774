// The paper's error measure (Eq. 2) and the parameter grid search it drives
// (the error surface of the paper's Figure 1).
#pragma once

#include <cstdint>
#include <vector>

#include "mocaplabel/core/labeling.hpp"
#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/core/progress.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "mocaplabel/som/params.hpp"

namespace mocaplabel {

struct SomError {
  std::vector<double> per_frame;  // (frames): NaN where a frame has no labeled point
  double mean = 0.0;              // over the frames with a value; NaN when there are none
};

// Eq. 2 per frame, E = sqrt((n / max_n)^2 + mean_i |x_i - s_i|): n the
// iterations the frame used, x_i its labeled points, s_i the neuron (position)
// each is labeled with, in metres. Needs the labeling's positions. Throws
// InvalidArgument when the labeling does not match the points, has no
// positions, or max_iterations < 1.
SomError som_error(const Labeling& labeling, const PointFrames& points, int max_iterations);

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
