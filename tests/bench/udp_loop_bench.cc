// The humanoid control loop over UDP: period jitter of a 500 Hz loop to the joint emulator on
// loopback (58 joints), one command/reply round trip, and the governor's cost per cycle.
// Target (issue 5): 500 Hz with loss and jitter measured; the governor a small part of 2 ms.
#include <cmath>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "core/backend/echo_backend.h"
#include "core/backend/governor.h"
#include "core/backend/player.h"
#include "core/robot/urdf_loader.h"
#include "hardware/emulators/joint_controller_emulator.h"
#include "hardware/emulators/joint_first_order_model.h"
#include "hardware/joint_controller/control_loop.h"
#include "hardware/joint_controller/udp_joint_backend.h"

namespace {

using namespace rehearse;

const core::RobotModel& Humanoid() {
  static const auto loaded =
      core::LoadRobotModel(std::string(REHEARSE_ASSET_DIR) + "/robots/humanoid58/humanoid58.urdf");
  return *loaded.model;
}

// `seconds` of a gesture on every joint, at 100 frames/s, inside the limits.
void Gesture(double seconds, std::vector<double>* times, Eigen::MatrixXd* q) {
  const core::RobotModel& model = Humanoid();
  const int frames = static_cast<int>(seconds * 100) + 1;
  q->resize(frames, model.num_positions());
  const Eigen::VectorXd lo = model.lower_limits();
  const Eigen::VectorXd hi = model.upper_limits();
  for (int f = 0; f < frames; ++f) {
    const double t = f / 100.0;
    times->push_back(t);
    for (int k = 0; k < model.num_positions(); ++k) {
      const double mid = 0.5 * (lo[k] + hi[k]);
      const double half = 0.3 * (hi[k] - lo[k]);
      (*q)(f, k) = mid + half * std::sin(0.8 * t + 0.1 * k);
    }
  }
}

// 500 Hz, real time, over loopback to the first-order emulator: 2 s of cycles per iteration.
void BM_UdpLoop500Hz(benchmark::State& state) {
  const core::RobotModel& model = Humanoid();
  const std::vector<std::string> joints = model.position_names();
  std::vector<double> times;
  Eigen::MatrixXd q;
  Gesture(2.0, &times, &q);
  // Start the emulator at the first frame so the ramp-in is short.
  const Eigen::VectorXd start = q.row(0).transpose();
  core::PlayerTiming timing;
  hardware::UdpLinkStats link;
  for (auto _ : state) {
    hardware::JointControllerEmulator emulator(
        std::make_unique<hardware::JointFirstOrderModel>(model, joints, 0.02, 0.001, start));
    emulator.Start();
    hardware::UdpJointBackend backend("udp://127.0.0.1:" + std::to_string(emulator.port()), joints,
                                      {.missing_window = 500});
    core::GovernorOptions options;
    options.period_s = 1.0 / 500.0;
    options.watchdog_timeout_s = 1.0;
    core::Governor governor(backend, core::JointLimitsFromModel(model, joints), options);
    core::Player player(times, q, governor, {.rate_hz = 500.0, .hold_s = 0.0});
    if (governor.Admit(true, false) != core::BackendStatus::kOk ||
        governor.Start(0.0) != core::BackendStatus::kOk) {
      state.SkipWithError("cannot start the UDP backend");
      return;
    }
    hardware::RunControlLoop(player, governor, {.realtime = true});
    (void)governor.Finish();
    emulator.Stop();
    timing = player.timing();
    link = backend.link_stats();
  }
  state.counters["cycles"] = static_cast<double>(timing.cycles);
  state.counters["late_cycles"] = static_cast<double>(timing.late_cycles);
  state.counters["max_jitter_ms"] = timing.max_jitter_s * 1e3;
  state.counters["rms_jitter_ms"] = timing.rms_jitter_s() * 1e3;
  state.counters["missing"] = static_cast<double>(link.missing_replies);
  state.counters["late_replies"] = static_cast<double>(link.late_replies);
  state.counters["rtt_max_ms"] = link.max_round_trip_s * 1e3;
}
BENCHMARK(BM_UdpLoop500Hz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// One COMMAND → STATE round trip for 58 joints on loopback, unpaced (encode, send, the
// emulator's decode and reply, receive, decode).
void BM_UdpRoundTrip58(benchmark::State& state) {
  const core::RobotModel& model = Humanoid();
  const std::vector<std::string> joints = model.position_names();
  hardware::JointControllerEmulator emulator(
      std::make_unique<hardware::JointFirstOrderModel>(model, joints));
  emulator.Start();
  hardware::UdpSocket socket;
  std::string error;
  if (!socket.Open({"127.0.0.1", 0}, &error) ||
      !socket.Connect({"127.0.0.1", emulator.port()}, &error)) {
    state.SkipWithError(error.c_str());
    return;
  }
  hardware::JointCommandMessage command;
  command.position.assign(joints.size(), 0.0);
  command.velocity.assign(joints.size(), 0.0);
  command.effort.assign(joints.size(), 0.0);
  std::vector<uint8_t> tx, rx(65536);
  hardware::JointStateMessage reply;
  for (auto _ : state) {
    ++command.sequence;
    if (!hardware::EncodeCommand(command, &tx) || socket.Send(tx) != 0) {
      state.SkipWithError("send failed");
      break;
    }
    long n = -1;
    while (n < 0) {
      if (!socket.WaitReadable(100)) break;
      n = socket.Receive(rx);
    }
    if (n < 0 || hardware::DecodeState({rx.data(), static_cast<size_t>(n)}, &reply) !=
                     hardware::DecodeStatus::kOk) {
      state.SkipWithError("no reply");
      break;
    }
  }
  emulator.Stop();
}
BENCHMARK(BM_UdpRoundTrip58)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The governor's limiter for 58 joints, one cycle (read, watchdog, limit, write) on a device
// that opens nothing.
void BM_GovernorCycle58(benchmark::State& state) {
  const core::RobotModel& model = Humanoid();
  const std::vector<std::string> joints = model.position_names();
  core::EchoBackend backend(joints, model.default_positions());
  core::Governor governor(backend, core::JointLimitsFromModel(model, joints));
  if (governor.Admit(true, false) != core::BackendStatus::kOk ||
      governor.Start(0.0) != core::BackendStatus::kOk) {
    state.SkipWithError("cannot start");
    return;
  }
  std::vector<double> times;
  Eigen::MatrixXd q;
  Gesture(10.0, &times, &q);
  double t = 0.0;
  Eigen::Index frame = 0;
  for (auto _ : state) {
    t += 0.002;
    const Eigen::VectorXd target = q.row(frame).transpose();
    benchmark::DoNotOptimize(governor.Cycle(t, target));
    frame = (frame + 1) % q.rows();
  }
}
BENCHMARK(BM_GovernorCycle58)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
