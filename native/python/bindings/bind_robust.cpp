// The robust labeler: RobustParams and robust_label.
#include "bindings.hpp"
#include "mocaplabel/core/labeling.hpp"
#include "mocaplabel/robust/robust_label.hpp"
#include "mocaplabel/skeleton/skeleton_model.hpp"

namespace mocaplabel::bindings {

void define_robust(py::module_& m) {
  using robust::RobustParams;
  py::class_<RobustParams>(m, "RobustParams",
                           "Tunables of the robust labeler. Distances are fractions of the template's height, so "
                           "the defaults fit any subject size.")
      .def(py::init<>())
      .def_readwrite("keep_positions", &RobustParams::keep_positions,
                     "Keep fitted marker positions (frames, markers, 3) in the result (default False: memory).")
      .def_readwrite("track_gate", &RobustParams::track_gate,
                     "Gate around the constant-velocity prediction, fraction of body height (default 0.06).")
      .def_readwrite("fill_gate", &RobustParams::fill_gate,
                     "Upper bound of the gate around a hidden marker predicted from its segment's visible mates "
                     "(the gate follows the fit: 1.5 x length_tolerance or 5 x the mates' worst residual), and "
                     "the residual scale of initialisation; fraction of body height (default 0.05).")
      .def_readwrite("length_tolerance", &RobustParams::length_tolerance,
                     "Tolerance on marker-to-marker distances when re-finding a segment, fraction of body "
                     "height (default 0.012) ...")
      .def_readwrite("length_slack", &RobustParams::length_slack,
                     "... plus this share of the distance itself (default 0.08; three times that across a joint).")
      .def_readwrite("confirm_frames", &RobustParams::confirm_frames,
                     "A marker re-found from segment distances alone keeps those labels only if its track then "
                     "lasts this many frames (default 10); shorter runs are taken as ghosts.")
      .def_readwrite("init_candidates", &RobustParams::init_candidates,
                     "Frames tried as starting points, one per equal window of the take (default 6).")
      .def_readwrite("reinit_share", &RobustParams::reinit_share,
                     "Re-initialise when fewer than this share of markers keep a label while the frame has at "
                     "least that many points (default 0.5).")
      .def_readwrite("backward_pass", &RobustParams::backward_pass,
                     "Second sweep in the other direction, merged with the first (default True).")
      .def_readwrite("refine_geometry", &RobustParams::refine_geometry,
                     "Measure the subject's own segment geometry after the first sweep (default True).")
      .def_readwrite("rigid_fragments", &RobustParams::rigid_fragments,
                     "Before measuring, give a marker left unlabeled (or whose labels do not keep their distances "
                     "to its mates) the free fragment that keeps them over the take (default True; needs fragments).")
      .def_readwrite("mirror_check", &RobustParams::mirror_check,
                     "Undo exchanges of two markers of a segment that mirror it, from the signs of the tetrahedra "
                     "it spans with the markers around it in the template (default True).")
      .def_readwrite("chain_check", &RobustParams::chain_check,
                     "Over each stretch of frames where both are labeled, undo an exchange of the labels of two "
                     "one-marker segments joined by a joint (elbow and wrist) when the distances to the markers "
                     "around them fit clearly better exchanged (default True).")
      .def_readwrite("pair_check", &RobustParams::pair_check,
                     "Over each stretch of frames where they are labeled, undo an exchange of the labels of two "
                     "markers of one segment, or three moved round, when the distances to the markers around them "
                     "fit clearly better undone (default True).")
      .def_readwrite("witness_check", &RobustParams::witness_check,
                     "Over each stretch of frames where they are labeled, undo an exchange of two markers of one "
                     "segment that its own distances cannot tell apart, shown by markers of an adjacent segment whose "
                     "distances to the two differ the same way over the rest of the take (default True).")
      .def_readwrite("shift_check", &RobustParams::shift_check,
                     "Undo labels shifted along a segment over a stretch (a label on a mate's point, its own point "
                     "unlabeled) when the segment's distances fit ten times better shifted back (default True; "
                     "needs fragments).")
      .def_readwrite("shape_merge", &RobustParams::shape_merge,
                     "Where the two sweeps label a segment differently in a frame, take the sweep whose labels fit "
                     "the segment's measured shape far better (default True).")
      .def_readwrite("fragment_vote", &RobustParams::fragment_vote,
                     "Give each fragment the label most of its length carries, after dropping the weaker of two "
                     "claims to one label by fragments seen in the same frame (default True).")
      .def_readwrite("cut_swaps", &RobustParams::cut_swaps,
                     "Cut a fragment where its points show it swapped ids with another (each continues where the "
                     "other was heading), so the tracker and the vote keep the parts apart (default True).")
      .def_readwrite("min_confidence", &RobustParams::min_confidence,
                     "Drop labels whose confidence is below this (default 0.0).")
      .def("__repr__", [](const RobustParams& p) {
        return "<RobustParams track_gate=" + std::to_string(p.track_gate) +
               " fill_gate=" + std::to_string(p.fill_gate) + " keep_positions=" + (p.keep_positions ? "True" : "False") +
               ">";
      });

  m.def(
      "robust_label",
      [](const SkeletonModel& model, const FloatArray& points, const py::object& fragments,
         const RobustParams& params, int up_axis, const py::object& progress) {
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
        Labeling result;
        {
          py::gil_scoped_release release;
          result = robust::robust_label(model, take, frag, params, up_axis, cb);
        }
        return result;
      },
      py::arg("model"), py::arg("points"), py::arg("fragments"), py::arg("params"), py::arg("up_axis") = 2,
      py::arg("progress") = py::none(),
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
Returns a Labeling: labels (frames, points) int32 marker index or -1 (ghosts, unknown), confidence
(frames, points) float32 in [0, 1], positions (frames, markers, 3) when params.keep_positions else
(0, markers, 3). The GIL is released while labeling. Raises ValueError on bad shapes or parameters.)doc");
}

}  // namespace mocaplabel::bindings
