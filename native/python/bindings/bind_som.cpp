// The self-organizing-map labeler (Weber, Ben Amor, Alexander 2008): its
// parameters, the take labeler, the PCA initialisation, the error metric
// (Eq. 2) and the parameter grid search.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>

#include "bindings.hpp"
#include "mocaplabel/som/error_metric.hpp"
#include "mocaplabel/som/grid_search.hpp"
#include "mocaplabel/som/pca_init.hpp"
#include "mocaplabel/som/som_labeler.hpp"
#include "param_bindings.hpp"

namespace mocaplabel::bindings {
namespace {

// Rows of a (P, 3) array whose coordinates are all finite.
Positions present_rows(const FloatArray& cloud) {
  if (cloud.ndim() != 2 || cloud.shape(1) != 3) throw InvalidArgument("cloud must have shape (points, 3)");
  const PointFrames one{cloud.data(), 1, static_cast<Index>(cloud.shape(0))};
  return frame_cloud(one, 0);
}

std::vector<double> non_empty(const std::vector<double>& v, const char* what) {
  if (v.empty()) throw InvalidArgument(std::string(what) + " must not be empty");
  return v;
}

}  // namespace

void define_som(py::module_& m) {
  py::class_<SomParams> params(m, "SomParams",
                               "Parameters of the SOM labeler. Defaults: the paper's optimum epsilon 0.049, sigma "
                               "0.03 m, lpm 0.4; at most 50 iterations per frame, converged when no neuron moves "
                               "1e-4 m or more.");
  define_params(params, som_param_table());
  params.def("validate", &SomParams::validate, "Raises ValueError naming the first bad value.");

  m.def(
      "som_label",
      [](const SkeletonModel& model, const FloatArray& points, const SomParams& params, std::uint64_t seed,
         const py::object& progress, const py::object& corrections) {
        const PointFrames view = point_frames(points);
        ProgressFn fn = progress_callback(progress);
        const std::vector<Correction> fixes = corrections_from(corrections);
        py::gil_scoped_release release;
        return som_label(model, view, params, seed, fn, fixes);
      },
      py::arg("model"), py::arg("points"), py::arg("params") = SomParams{}, py::arg("seed") = 0,
      py::arg("progress") = py::none(), py::arg("corrections") = py::none(),
      "Labels a take with the self-organizing map of Weber et al. (2008).\n\n"
      "model: the SkeletonModel whose rest positions (metres) are the map's neurons.\n"
      "points: (frames, slots, 3) float32 metres, NaN for empty slots (a float32 C-contiguous array is not "
      "copied).\n"
      "params: SomParams. seed: the presentation order's random seed (same seed, same result).\n"
      "progress: optional progress(done_frames, total_frames) -> bool; False cancels (raises Cancelled).\n"
      "corrections: optional (frame, slot, marker index or None) items, hard constraints from their frame on "
      "along the slot's points; a corrected marker's neuron moves onto its point.\n"
      "Frame 0 initialises the neurons by PCA alignment (som_initialise); every frame then adapts them, starting "
      "from the previous frame's. Returns a Labeling: labels = nearest neuron of each point, confidence = "
      "exp(-d^2 / (2 sigma^2)) of the point's distance d to it, positions = the neurons after each frame, "
      "iterations = iterations used (0 for a frame without points). Raises ValueError on bad shapes or "
      "parameters, an empty take or a first frame without points. Runs without the GIL.");

  m.def(
      "som_initialise",
      [](const SkeletonModel& model, const FloatArray& cloud) {
        Positions rows = present_rows(cloud);
        py::gil_scoped_release release;
        return som_initialise(model, rows);
      },
      py::arg("model"), py::arg("cloud"),
      "The SOM's initial neurons for one frame: cloud (points, 3) float32 metres, NaN rows ignored. The model's "
      "rest positions and the cloud are centred on their geometric medians, the model's principal axes "
      "(ordered by extent) mapped onto the cloud's, scaled to the cloud's extents and moved to its median; of the four "
      "sign choices that keep the mapping a "
      "proper rotation, the best fitting one is kept. Returns (markers, 3) float64 metres. Raises ValueError "
      "when the cloud has no point.");

  m.def(
      "som_error",
      [](const Labeling& labeling, const FloatArray& points, int max_iterations) {
        const PointFrames view = point_frames(points);
        SomError e;
        {
          py::gil_scoped_release release;
          e = som_error(labeling, view, max_iterations);
        }
        const double mean = e.mean;
        const py::ssize_t frames = static_cast<py::ssize_t>(e.per_frame.size());
        return py::make_tuple(to_numpy(std::move(e.per_frame), {frames}), mean);
      },
      py::arg("labeling"), py::arg("points"), py::arg("max_iterations") = SomParams{}.max_iterations,
      "The paper's error (Eq. 2) of a SOM labeling: per frame E = sqrt((n / max_iterations)^2 + mean_i "
      "|x_i - s_i|) with n the frame's iterations, x_i its labeled points and s_i the neuron (positions) each is "
      "labeled with, metres. points: the (frames, slots, 3) take the labeling was made from. Returns "
      "(per_frame (frames,) float64, NaN where a frame has no labeled point; mean over the other frames). Raises "
      "ValueError when the labeling does not match the take or has no positions.");

  m.def(
      "som_grid_search",
      [](const SkeletonModel& model, const FloatArray& points, const std::vector<double>& epsilons,
         const std::vector<double>& sigmas, const std::vector<double>& lpms, int max_iterations, double tolerance,
         bool symmetric_lengths, std::uint64_t seed, const py::object& progress) {
        const PointFrames view = point_frames(points);
        ProgressFn fn = progress_callback(progress);
        SomParams base;
        base.max_iterations = max_iterations;
        base.tolerance = tolerance;
        base.symmetric_lengths = symmetric_lengths;
        SomGrid g;
        {
          py::gil_scoped_release release;
          g = som_grid_search(model, view, non_empty(epsilons, "epsilons"), non_empty(sigmas, "sigmas"),
                              non_empty(lpms, "lpms"), base, seed, fn);
        }
        const auto shape =
            std::vector<py::ssize_t>{static_cast<py::ssize_t>(epsilons.size()), static_cast<py::ssize_t>(sigmas.size()),
                                     static_cast<py::ssize_t>(lpms.size())};
        const py::tuple best = py::make_tuple(g.best_epsilon, g.best_sigma, g.best_lpm);
        return py::make_tuple(to_numpy(std::move(g.errors), shape), best);
      },
      py::arg("model"), py::arg("points"), py::arg("epsilons"), py::arg("sigmas"), py::arg("lpms"),
      py::arg("max_iterations") = SomParams{}.max_iterations, py::arg("tolerance") = SomParams{}.tolerance,
      py::arg("symmetric_lengths") = false, py::arg("seed") = 0, py::arg("progress") = py::none(),
      "The error surface of the paper's Figure 1: labels the take (som_label, same seed) once per (epsilon, "
      "sigma, lpm) of the three lists (max_iterations, tolerance and symmetric_lengths as in SomParams) and "
      "scores each run with som_error's mean.\n"
      "points: (frames, slots, 3) float32 metres, NaN for empty slots. progress(done, total) counts frames over "
      "all runs; False cancels (Cancelled).\n"
      "Returns (errors (len(epsilons), len(sigmas), len(lpms)) float64, (epsilon, sigma, lpm) with the smallest "
      "error, the first in row-major order on a tie). Raises ValueError on empty lists or bad values. Runs "
      "without the GIL.");
}

}  // namespace mocaplabel::bindings
