#include "mocaplabel/som/error_metric.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {

SomError som_error(const Labeling& labeling, const PointFrames& points, int max_iterations) {
  if (max_iterations < 1) throw InvalidArgument("max_iterations must be at least 1");
  if (labeling.frames != points.frames || labeling.points != points.points)
    throw InvalidArgument("the labeling is for (" + std::to_string(labeling.frames) + ", " +
                          std::to_string(labeling.points) + ") points, the take has (" + std::to_string(points.frames) +
                          ", " + std::to_string(points.points) + ")");
  if (labeling.positions.size() != static_cast<size_t>(labeling.frames * labeling.markers * 3))
    throw InvalidArgument("the error metric needs the labeling's positions (the neurons of every frame)");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  SomError out;
  out.per_frame.assign(static_cast<size_t>(points.frames), nan);
  double sum = 0.0;
  Index counted = 0;
  for (Index f = 0; f < points.frames; ++f) {
    double distance = 0.0;
    Index labeled = 0;
    for (Index s = 0; s < points.points; ++s) {
      const int label = labeling.labels[f * points.points + s];
      if (label < 0 || !points.present(f, s)) continue;
      if (label >= labeling.markers) throw InvalidArgument("a label exceeds the labeling's marker count");
      const float* neuron = labeling.positions.data() + (f * labeling.markers + label) * 3;
      const Eigen::Vector3d s_i(neuron[0], neuron[1], neuron[2]);
      distance += (points.at(f, s) - s_i).norm();
      ++labeled;
    }
    if (labeled == 0) continue;
    const double ratio = static_cast<double>(labeling.iterations[f]) / max_iterations;
    const double e = std::sqrt(ratio * ratio + distance / static_cast<double>(labeled));
    out.per_frame[f] = e;
    sum += e;
    ++counted;
  }
  out.mean = counted > 0 ? sum / static_cast<double>(counted) : nan;
  return out;
}

}  // namespace mocaplabel
