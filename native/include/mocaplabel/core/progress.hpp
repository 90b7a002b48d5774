// Progress reporting for long native work. The callback may be empty; when it
// returns false the work stops by throwing Cancelled.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {

// done, total -> keep going?
using ProgressFn = std::function<bool(std::int64_t done, std::int64_t total)>;

// Calls the callback about 100 times over a run, and besides at least every
// kPollInterval while work goes on between two of those (a stage that
// cannot count its work calls poll()), so that a cancel is honoured within
// a fraction of a second; a callback that takes the GIL costs nothing
// measurable at that rate.
class ProgressReporter {
 public:
  static constexpr std::chrono::milliseconds kPollInterval{100};

  ProgressReporter(const ProgressFn& fn, std::int64_t total)
      : fn_(fn), total_(total), step_(total / 100 > 0 ? total / 100 : 1) {}

  void update(std::int64_t done) {
    done_ = std::min(done, total_);
    if (!fn_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done_ != total_ && done_ < next_ && now < next_poll_) return;
    if (done_ >= next_) next_ = done_ + step_;
    next_poll_ = now + kPollInterval;
    if (!fn_(done_, total_)) throw Cancelled();
  }
  // Work goes on without a new count: asks the callback again when
  // kPollInterval has passed since it was last asked.
  void poll() { update(done_); }

 private:
  const ProgressFn& fn_;
  std::int64_t total_;
  std::int64_t step_;
  std::int64_t next_ = 0;
  std::int64_t done_ = 0;
  std::chrono::steady_clock::time_point next_poll_{};
};

}  // namespace mocaplabel
