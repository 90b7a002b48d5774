// What the stages of the robust pipeline share while labeling one piece of
// a take (take_pieces: the frames between losses of the whole body): the
// piece, the template and the subject measured on it, the start, and the
// labels of both sweeps. Every stage reads and writes this and nothing else.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mocaplabel/core/point_frames.hpp"
#include "mocaplabel/core/progress.hpp"
#include "mocaplabel/robust/robust_params.hpp"
#include "robust/body_model.hpp"
#include "robust/take_pieces.hpp"
#include "start.hpp"

namespace mocaplabel::robust {

struct PieceState {
  PieceState(const BodyModel& templ_, const PointFrames& take_, const std::int32_t* fragments_, FrameRange seen_,
             const RobustParams& params_, const Eigen::Vector3d& up_, std::int32_t* labels_, float* confidence_,
             float* positions_, const std::int32_t* forced_, ProgressReporter& progress_, Index& done_)
      : templ(templ_),
        take(take_),
        fragments(fragments_),
        seen(seen_),
        params(params_),
        up(up_),
        labels(labels_),
        confidence(confidence_),
        positions(positions_),
        forced(forced_),
        body(templ_),
        calibrated(templ_),
        progress(progress_),
        done(done_) {}

  const BodyModel& templ;  // as the user gave it
  const PointFrames take;  // the piece's frames
  const std::int32_t* fragments;  // the piece's rows of the fragment ids, or null
  // The piece's frames from its first to its last one that is not lost
  // (piece frame numbers; begin -1 when every frame is lost).
  FrameRange seen;
  const RobustParams& params;
  const Eigen::Vector3d up;
  std::int32_t* labels;  // the piece's rows of the result
  float* confidence;
  float* positions;  // null unless params.keep_positions
  // The piece's rows of the labels the user's corrections force
  // (ForcedLabels), or null: kept by every stage.
  const std::int32_t* forced;

  Start start;
  BodyModel body;  // the subject: the template at its size, then measured on the take
  // What exchanges are judged by once the take is measured (measure_subject):
  // the template at the subject's size with every distance between two
  // markers of one segment as the take measured it, where it held rigid over
  // the take (another subject wears the markers at other distances), the
  // template's elsewhere. Never the measured joint spreads: a check that
  // finds labels exchanged must not judge by what those labels measured
  // across a joint.
  BodyModel calibrated;
  // The second sweep's labels, merged into `labels` by the merge stages.
  std::vector<std::int32_t> labels2;
  std::vector<float> confidence2;

  ProgressReporter& progress;
  Index& done;  // frames swept so far, for progress

  bool found() const { return start.frame >= 0; }
  bool two_sweeps() const { return params.backward_pass && take.frames > 1; }
  // Residual scale of the start (metres at template size).
  double init_gate() const { return params.fill_gate * templ.height(); }
  // Distance tolerance on the subject.
  double tolerance() const { return params.length_tolerance * body.height(); }
};

}  // namespace mocaplabel::robust
