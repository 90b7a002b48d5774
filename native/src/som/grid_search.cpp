#include "mocaplabel/som/grid_search.hpp"

#include <cmath>
#include <limits>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/som/error_metric.hpp"
#include "mocaplabel/som/som_labeler.hpp"

namespace mocaplabel {

SomGrid som_grid_search(const SkeletonModel& model, const PointFrames& points, const std::vector<double>& epsilons,
                        const std::vector<double>& sigmas, const std::vector<double>& lpms, const SomParams& base,
                        std::uint64_t seed, const ProgressFn& progress) {
  if (epsilons.empty() || sigmas.empty() || lpms.empty())
    throw InvalidArgument("the grid search needs at least one value of each of epsilon, sigma and lpm");
  // Check every triple before the long work starts.
  for (double e : epsilons)
    for (double s : sigmas)
      for (double l : lpms) {
        SomParams p = base;
        p.epsilon = e, p.sigma = s, p.lpm = l;
        p.validate();
      }

  SomGrid grid{epsilons, sigmas, lpms, {}, 0.0, 0.0, 0.0};
  grid.errors.reserve(epsilons.size() * sigmas.size() * lpms.size());
  const Index cells = static_cast<Index>(epsilons.size() * sigmas.size() * lpms.size());
  ProgressReporter overall(progress, cells * points.frames);
  double best = std::numeric_limits<double>::infinity();
  Index cell = 0;
  for (double e : epsilons)
    for (double s : sigmas)
      for (double l : lpms) {
        SomParams p = base;
        p.epsilon = e, p.sigma = s, p.lpm = l;
        ProgressFn inner;
        if (progress)
          inner = [&](std::int64_t done, std::int64_t) {
            overall.update(cell * points.frames + done);
            return true;
          };
        const double err = som_error(som_label(model, points, p, seed, inner), points, p.max_iterations).mean;
        grid.errors.push_back(err);
        if (std::isfinite(err) && err < best) best = err, grid.best_epsilon = e, grid.best_sigma = s, grid.best_lpm = l;
        ++cell;
      }
  return grid;
}

}  // namespace mocaplabel
