// Learning a marker from the take itself when the template is another
// build: a real marker's trajectory keeps a nearly constant distance to the
// markers that move with it (its segment mates and the marker at its joint),
// frame after frame, while a point of another segment (a torso marker beside
// a swinging elbow) does not, and a ghost does not last. After the first
// sweep, a marker that is left unlabeled, or whose labels do not keep their
// distances, takes the free fragment that keeps them best, within a broad
// range of the template's lengths (parent segments first; a mate whose label
// sits on the marker's own point is exchanged instead; a fragment goes to
// the unlabeled marker that fits it closest). Then a marker with no label
// that the template places elsewhere on its segment takes the free point
// that moves rigidly with its segment, and one whose point another marker
// holds gets it when that marker has a free fragment of its own. The
// subject's lengths are then measured from these like from any confident
// label (subject_geometry).
#pragma once

#include <cstdint>
#include <functional>

#include "mocaplabel/core/point_frames.hpp"
#include "robust/body_model.hpp"

namespace mocaplabel::robust {

struct RigidFragmentOptions {
  // A distance "keeps" when 90 % of its samples are within this of its
  // median (metres; the tracker's length tolerance).
  double tolerance = 0.02;
  // Fewest sampled frames a fragment must share with a mate to be judged
  // (a ghost does not last this long).
  Index min_frames = 20;
  // Confidence given to adopted samples.
  float confidence = 0.6f;
  // Called between two candidates (ProgressReporter::poll: a cancel is
  // honoured while a poor fit leaves many free fragments to judge); may be empty.
  std::function<void()> poll;
};

// Relabels in place: labels and confidence are (frames, points) as the
// sweeps write them; fragments the (frames, points) trajectory ids (-1 none).
// Returns how many markers took a fragment.
int adopt_rigid_fragments(const BodyModel& body, const PointFrames& take, const std::int32_t* fragments,
                          const RigidFragmentOptions& options, std::int32_t* labels, float* confidence);

}  // namespace mocaplabel::robust
