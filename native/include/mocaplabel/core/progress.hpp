// Progress reporting for long native work. The callback may be empty; when it
// returns false the work stops by throwing Cancelled.
#pragma once

#include <cstdint>
#include <functional>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {

// done, total -> keep going?
using ProgressFn = std::function<bool(std::int64_t done, std::int64_t total)>;

// Calls the callback at most about 100 times over a run, so that a callback
// that takes the GIL costs nothing measurable.
class ProgressReporter {
 public:
  ProgressReporter(const ProgressFn& fn, std::int64_t total)
      : fn_(fn), total_(total), step_(total / 100 > 0 ? total / 100 : 1) {}

  void update(std::int64_t done) {
    if (!fn_) return;
    if (done != total_ && done < next_) return;
    next_ = done + step_;
    if (!fn_(done, total_)) throw Cancelled();
  }

 private:
  const ProgressFn& fn_;
  std::int64_t total_;
  std::int64_t step_;
  std::int64_t next_ = 0;
};

}  // namespace mocaplabel
