// Tunables of the robust labeler. Distances are fractions of the template's
// height, so one set of defaults serves any subject size and unit-free
// geometry; none is fitted to a particular take. The initialisers below are
// the defaults; robust_param_table() (robust_params.cpp) gives each its range
// and help, and says why the default is what it is.
#pragma once

#include <vector>

#include "mocaplabel/core/param_table.hpp"

namespace mocaplabel::robust {

struct RobustParams {
  bool keep_positions = false;
  double track_gate = 0.06;
  double fill_gate = 0.05;
  double length_tolerance = 0.012;
  double length_slack = 0.08;
  int confirm_frames = 10;
  int init_candidates = 24;
  int judged_starts = 3;
  double reinit_share = 0.5;
  bool backward_pass = true;
  bool refine_geometry = true;
  bool rigid_fragments = true;
  bool mirror_check = true;
  bool chain_check = true;
  bool pair_check = true;
  bool witness_check = true;
  bool shift_check = true;
  bool shape_merge = true;
  bool fragment_vote = true;
  bool cut_swaps = true;
  double min_confidence = 0.0;
  bool trace_stages = false;
};

// Every member of RobustParams, in declaration order.
const std::vector<ParamInfo<RobustParams>>& robust_param_table();

}  // namespace mocaplabel::robust
