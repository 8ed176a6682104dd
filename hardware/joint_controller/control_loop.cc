#include "hardware/joint_controller/control_loop.h"

#include <time.h>

#include <cerrno>
#include <cmath>

namespace rehearse::hardware {

double MonotonicSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {

void SleepUntil(double deadline_s) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(deadline_s));
  ts.tv_nsec = static_cast<long>((deadline_s - std::floor(deadline_s)) * 1e9);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

int64_t RunControlLoop(core::Player& player, core::Governor& governor,
                       const ControlLoopOptions& options, const ControlLoopHooks& hooks) {
  const double period_s = player.period_s();
  const double origin_s = MonotonicSeconds();
  int64_t cycle = 0;
  while (!player.finished()) {
    ++cycle;
    const double deadline_s = static_cast<double>(cycle) * period_s;
    double now_s = deadline_s;
    if (options.realtime) {
      SleepUntil(origin_s + deadline_s);
      now_s = MonotonicSeconds() - origin_s;
    }
    if ((hooks.stop_requested && hooks.stop_requested()) || now_s > options.max_duration_s) {
      governor.RequestStop();
    }
    (void)player.Cycle(now_s);
    if (hooks.on_cycle) hooks.on_cycle(player, governor);
  }
  return cycle;
}

}  // namespace rehearse::hardware
