// Face-board link over a pseudo-terminal: how many SET_TARGETS frames (60 bytes) per second the
// emulated board receives, and with what latency. A pty moves bytes as fast as the kernel
// copies them, so the emulator models the wire: at --baud it lets 10 bits per byte through
// (8N1), and the host's writes back up in the pty as they would in a UART driver. The wire
// limit at 115200 baud is 11520 bytes/s / 60 bytes = 192 frames/s.
#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "hardware/emulators/face_board_emulator.h"
#include "hardware/face_board/face_board_client.h"

namespace rehearse::hardware {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<int16_t> Frame(int64_t k) {
  std::vector<int16_t> counts(FACE_MAX_SERVOS);
  for (size_t i = 0; i < counts.size(); ++i)
    counts[i] = static_cast<int16_t>((k * 13 + static_cast<int64_t>(i) * 101) % 12000 - 6000);
  return counts;
}

// Waits (bounded) until the board has `count` frames.
std::vector<ReceivedTargets> WaitForBoard(const FaceBoardEmulator& emulator,
                                          FaceBoardClient& client, size_t count) {
  const auto end = Clock::now() + std::chrono::seconds(30);
  std::vector<ReceivedTargets> got = emulator.received_targets();
  while (got.size() < count && Clock::now() < end) {
    (void)client.Poll(5);
    got = emulator.received_targets();
  }
  return got;
}

// As fast as the host can write: the sustained rate the board receives.
void BM_FaceStreamMaxRate(benchmark::State& state) {
  FaceEmulatorOptions options;
  options.baud = static_cast<int>(state.range(0));
  FaceBoardEmulator emulator(options);
  FaceBoardClient client(SerialPort::Open(emulator.pty_path()));
  int64_t k = 0;
  for (auto _ : state) {
    if (client.SendTargetCounts(Frame(k++)) != FaceLinkStatus::kOk) {
      state.SkipWithError("write failed");
      break;
    }
    (void)client.Poll(0);
  }
  const std::vector<ReceivedTargets> got = WaitForBoard(emulator, client, static_cast<size_t>(k));
  if (got.size() < 2) return;
  const double span_s = (got.back().board_ms - got.front().board_ms) / 1000.0;
  state.counters["board_frames_per_s"] =
      span_s > 0 ? static_cast<double>(got.size() - 1) / span_s : 0.0;
  state.counters["frames_lost"] = static_cast<double>(k) - static_cast<double>(got.size());
  state.counters["write_timeouts"] = static_cast<double>(client.counters().write_timeouts);
  if (options.baud > 0) state.counters["wire_limit_per_s"] = options.baud / 10.0 / 60.0;
}
BENCHMARK(BM_FaceStreamMaxRate)
    ->Arg(115200)
    ->Arg(0)
    ->Iterations(1500)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A control loop at a fixed rate (Hz = the argument) with telemetry polled between frames: the
// rate the board receives, and the latency from the host's write to the board's parser.
void BM_FaceStreamPaced(benchmark::State& state) {
  const double rate_hz = static_cast<double>(state.range(0));
  FaceBoardEmulator emulator;  // 115200 baud
  FaceBoardClient client(SerialPort::Open(emulator.pty_path()));
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  std::vector<Clock::time_point> sent_at;
  auto next = Clock::now();
  int64_t k = 0;
  int64_t late = 0;
  for (auto _ : state) {
    std::this_thread::sleep_until(next);
    if (Clock::now() - next > period) ++late;
    next += period;
    sent_at.push_back(Clock::now());
    if (client.SendTargetCounts(Frame(k++)) != FaceLinkStatus::kOk) {
      state.SkipWithError("write failed");
      break;
    }
    (void)client.Poll(0);
  }
  const std::vector<ReceivedTargets> got = WaitForBoard(emulator, client, static_cast<size_t>(k));
  if (got.size() < 2) return;
  const uint16_t first_seq = got.front().seq;
  double sum_ms = 0.0;
  double max_ms = 0.0;
  for (const ReceivedTargets& r : got) {
    const size_t index = static_cast<uint16_t>(r.seq - first_seq);
    if (index >= sent_at.size()) continue;
    const double arrival_ms =
        std::chrono::duration<double, std::milli>(
            emulator.start_time() + std::chrono::milliseconds(r.board_ms) - sent_at[index])
            .count();
    sum_ms += arrival_ms;
    max_ms = std::max(max_ms, arrival_ms);
  }
  const double span_s = (got.back().board_ms - got.front().board_ms) / 1000.0;
  state.counters["board_frames_per_s"] = static_cast<double>(got.size() - 1) / span_s;
  state.counters["latency_mean_ms"] = sum_ms / static_cast<double>(got.size());
  state.counters["latency_max_ms"] = max_ms;
  state.counters["late_cycles"] = static_cast<double>(late);
  state.counters["telemetry_per_s"] =
      static_cast<double>(client.counters().telemetry_received) / span_s;
}
BENCHMARK(BM_FaceStreamPaced)
    ->Arg(100)
    ->Arg(180)
    ->Iterations(500)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace rehearse::hardware

BENCHMARK_MAIN();
