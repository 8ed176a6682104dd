#pragma once

#include <functional>

#include "core/backend/player.h"

namespace rehearse::hardware {

/// How RunControlLoop paces the cycles.
struct ControlLoopOptions {
  /// Pace the cycles on CLOCK_MONOTONIC, sleeping until each deadline (absolute deadlines, so
  /// a late cycle does not shift the ones after it). When false, time is synthetic: cycle k
  /// happens at k × period, as fast as the backend goes (a simulation faster than real time).
  bool realtime = true;
  /// Request a safe stop after this long (s of loop time) whatever the motion (a bound for
  /// tests and runaway runs).
  double max_duration_s = 3600.0;
};

/// Callbacks of RunControlLoop, each optional.
struct ControlLoopHooks {
  /// Polled every cycle; true requests a safe stop (e.g. a signal arrived).
  std::function<bool()> stop_requested;
  /// Called after every cycle (progress display).
  std::function<void(const core::Player&, const core::Governor&)> on_cycle;
};

/// Runs `player` (whose governor must have been started at loop time 0) until it is done or
/// stopped. Passes each cycle its time in s since the loop began. Returns the number of cycles.
int64_t RunControlLoop(core::Player& player, core::Governor& governor,
                       const ControlLoopOptions& options, const ControlLoopHooks& hooks = {});

/// Seconds on CLOCK_MONOTONIC (for the app's loop and for starting the governor on the same
/// clock as RunControlLoop).
double MonotonicSeconds();

}  // namespace rehearse::hardware
