// Which stage of the robust pipeline last changed each label: run with
// RobustParams::trace_stages, it lets a wrong label be traced to the stage
// that wrote it. Off, it costs nothing; on, one copy of a stage's labels
// while it runs and one byte per cell.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "mocaplabel/core/point_frames.hpp"

namespace mocaplabel::robust {

class StageTrace {
 public:
  StageTrace(bool on, size_t cells) : on_(on) {
    if (on_) changed_by_.assign(cells, -1);
  }

  // Runs `stage` (which changes labels[0, count), the take's cells from
  // `first_cell` on) and marks every label it changed with the stage's name.
  template <class Run>
  void run(const char* name, std::int32_t* labels, size_t first_cell, size_t count, Run&& stage) {
    if (!on_) {
      stage();
      return;
    }
    before_.assign(labels, labels + count);
    stage();
    const std::int8_t id = stage_id(name);
    for (size_t c = 0; c < count; ++c)
      if (labels[c] != before_[c]) changed_by_[first_cell + c] = id;
  }

  const std::vector<std::string>& names() const { return names_; }
  std::vector<std::int8_t>& changed_by() { return changed_by_; }

 private:
  std::int8_t stage_id(const char* name) {
    auto at = std::find(names_.begin(), names_.end(), name);
    if (at == names_.end()) at = names_.insert(names_.end(), name);
    return static_cast<std::int8_t>(at - names_.begin());
  }

  bool on_;
  std::vector<std::string> names_;
  std::vector<std::int8_t> changed_by_;  // per cell: index into names_, -1 = never labeled
  std::vector<std::int32_t> before_;
};

}  // namespace mocaplabel::robust
