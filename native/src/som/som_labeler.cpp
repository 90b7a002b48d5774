#include "mocaplabel/som/som_labeler.hpp"

#include <cmath>

#include "mocaplabel/core/errors.hpp"
#include "mocaplabel/som/pca_init.hpp"
#include "mocaplabel/som/som_frame.hpp"

namespace mocaplabel {

Positions frame_cloud(const PointFrames& points, Index frame) {
  Index n = 0;
  for (Index s = 0; s < points.points; ++s) n += points.present(frame, s) ? 1 : 0;
  Positions cloud(n, 3);
  Index row = 0;
  for (Index s = 0; s < points.points; ++s)
    if (points.present(frame, s)) cloud.row(row++) = points.at(frame, s).transpose();
  return cloud;
}

Labeling som_label(const SkeletonModel& model, const PointFrames& points, const SomParams& params, std::uint64_t seed,
                   const ProgressFn& progress, const std::vector<Correction>& corrections) {
  params.validate();
  require_points(points);
  if (model.marker_count() < 1) throw InvalidArgument("the skeleton model has no markers");
  const Positions first = frame_cloud(points, 0);
  if (first.rows() == 0)
    throw InvalidArgument("the first frame has no points, so the SOM cannot be initialised (trim the take)");

  const SomTree tree(model);
  const Index n_markers = model.marker_count();
  const ForcedLabels forced(points, nullptr, corrections, static_cast<int>(n_markers));
  Labeling out(points.frames, points.points, n_markers);
  Positions neurons = som_initialise(model, first);
  const double two_sigma2 = 2.0 * params.sigma * params.sigma;
  ProgressReporter reporter(progress, points.frames);
  reporter.update(0);

  for (Index f = 0; f < points.frames; ++f) {
    SplitMix64 rng = frame_stream(seed, static_cast<std::uint64_t>(f));
    out.iterations[f] = adapt_frame(neurons, f == 0 ? first : frame_cloud(points, f), tree, params, rng);
    // A corrected marker's neuron sits on its point, so the next frames adapt
    // from the corrected body.
    if (!forced.empty())
      for (Index s = 0; s < points.points; ++s) {
        const std::int32_t m = forced.data()[points.cell(f, s)];
        if (m >= 0) neurons.row(m) = points.at(f, s).transpose();
      }
    float* stored = out.positions.data() + f * n_markers * 3;
    for (Index m = 0; m < n_markers; ++m)
      for (int k = 0; k < 3; ++k) stored[m * 3 + k] = static_cast<float>(neurons(m, k));
    // The paper's rule: each point takes the label of its nearest neuron.
    for (Index s = 0; s < points.points; ++s) {
      if (!points.present(f, s)) continue;
      const Eigen::Vector3d x = points.at(f, s);
      const int b = nearest_neuron(neurons, x);
      const double d2 = (neurons.row(b) - x.transpose()).squaredNorm();
      out.labels[f * points.points + s] = b;
      out.confidence[f * points.points + s] = static_cast<float>(std::exp(-d2 / two_sigma2));
    }
    if (!forced.empty())
      impose_forced(forced.data() + f * points.points, 1, points.points, out.labels.data() + f * points.points,
                    out.confidence.data() + f * points.points);
    reporter.update(f + 1);
  }
  return out;
}

}  // namespace mocaplabel
