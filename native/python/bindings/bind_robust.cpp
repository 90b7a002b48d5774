// The robust labeler: RobustParams and robust_label.
#include "bindings.hpp"
#include "mocaplabel/core/labeling.hpp"
#include "mocaplabel/robust/robust_label.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"
#include "param_bindings.hpp"

namespace mocaplabel::bindings {

void define_robust(py::module_& m) {
  using robust::RobustParams;
  py::class_<RobustParams> params(m, "RobustParams",
                                  "Tunables of the robust labeler. Distances are fractions of the template's height, "
                                  "so the defaults fit any subject size.");
  define_params(params, robust::robust_param_table());

  m.def(
      "robust_label",
      [](const SkeletonModel& model, const FloatArray& points, const py::object& fragments, const RobustParams& params,
         int up_axis, const py::object& progress, const py::object& corrections) {
        const PointFrames take = point_frames(points);
        IntArray frag_array;
        const std::int32_t* frag = nullptr;
        if (!fragments.is_none()) {
          frag_array = fragments.cast<IntArray>();
          if (frag_array.ndim() != 2 || frag_array.shape(0) != take.frames || frag_array.shape(1) != take.points)
            throw InvalidArgument("fragments must have shape (frames, points) like points[..., 0]");
          frag = frag_array.data();
        }
        robust::validate(params);
        if (up_axis < 0 || up_axis > 2) throw InvalidArgument("up_axis must be 0 (X), 1 (Y) or 2 (Z)");
        ProgressFn cb = progress_callback(progress);
        const std::vector<Correction> fixes = corrections_from(corrections);
        Labeling result;
        {
          py::gil_scoped_release release;
          result = robust::robust_label(model, take, frag, params, up_axis, cb, fixes);
        }
        return result;
      },
      py::arg("model"), py::arg("points"), py::arg("fragments"), py::arg("params"), py::arg("up_axis") = 2,
      py::arg("progress") = py::none(), py::arg("corrections") = py::none(),
      R"doc(Labels a whole take with the robust method.

model: SkeletonModel, the template (same subject or another; any size).
points: (frames, points, 3) float32 metres, NaN for empty slots, in any order per frame (a float32
    C-contiguous array is used without copying).
fragments: (frames, points) int32 trajectory id of each point (-1 for none), or None. Points of one
    fragment keep one label unless the evidence says the trajectory swapped.
params: RobustParams.
up_axis: the take's vertical axis, 0 (X), 1 (Y) or 2 (Z).
progress: optional callable progress(done, total) -> bool|None, called about 100 times; returning
    False cancels and raises Cancelled.
corrections: optional (frame, point slot, marker index or None) items: hard constraints, each from its
    frame on along the slot's fragment (later ones win where they overlap); the sweeps track on from a
    corrected frame, so the fix reaches the rest of the take.
Returns a Labeling: labels (frames, points) int32 marker index or -1 (ghosts, unknown), confidence
(frames, points) float32 in [0, 1], positions (frames, markers, 3) when params.keep_positions else
(0, markers, 3). The GIL is released while labeling. Raises ValueError on bad shapes or parameters.)doc");
}

}  // namespace mocaplabel::bindings
