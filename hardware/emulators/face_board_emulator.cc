#include "hardware/emulators/face_board_emulator.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <utility>

namespace rehearse::hardware {
namespace {

using Clock = std::chrono::steady_clock;

uint64_t SplitMix64(uint64_t* state) {
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Uniform(uint64_t* state) {
  return static_cast<double>(SplitMix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

void CheckProbability(double p, const char* name) {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::runtime_error(std::string("face emulator: ") + name +
                             " must be a probability in [0, 1], found " + std::to_string(p));
  }
}

struct TimedByte {
  Clock::time_point due;
  uint8_t byte;
};

}  // namespace

FaceBoardEmulator::FaceBoardEmulator(FaceEmulatorOptions options)
    : options_(std::move(options)), pty_path_(pty_.slave_path()), start_(Clock::now()) {
  CheckProbability(options_.faults.drop, "drop");
  CheckProbability(options_.faults.corrupt, "corrupt");
  if (options_.faults.delay_ms < 0 || options_.faults.delay_ms > 10000) {
    throw std::runtime_error("face emulator: delay must be 0 .. 10000 ms, found " +
                             std::to_string(options_.faults.delay_ms));
  }
  if (!(options_.faults.disconnect_after_s >= 0.0)) {
    throw std::runtime_error("face emulator: disconnect-after must be >= 0 s");
  }
  if (options_.baud < 0) {
    throw std::runtime_error("face emulator: baud must be >= 0, found " +
                             std::to_string(options_.baud));
  }
  FaceBoardConfig config;
  config.servos = options_.servos;
  config.watchdog_ms = options_.watchdog_ms;
  config.telemetry_period_ms = options_.telemetry_period_ms;
  face_board_settings settings{};
  std::vector<face_servo_config> records;
  try {
    settings = ToFirmwareSettings(config);
    for (size_t i = 0; i < config.servos.size(); ++i) {
      if (config.servos[i].id != static_cast<int>(i)) {
        throw std::invalid_argument("servo ids must be 0 .. N-1 in order");
      }
      records.push_back(ToFirmwareServo(config.servos[i], "servo " + config.servos[i].joint));
    }
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("face emulator: ") + e.what());
  }
  if (face_fw_init(&fw_, &settings, records.data(), &FaceBoardEmulator::OnBoardWrite, this, 0) !=
      0) {
    throw std::runtime_error("face emulator: the firmware refused the servo table");
  }
  face_fw_set_frame_hook(&fw_, &FaceBoardEmulator::OnHostFrame, this);
  face_parser_init(&clean_host_);
  face_parser_init(&clean_board_);
  host_rng_ = options_.faults.seed;
  board_rng_ = SplitMix64(&host_rng_) ^ 0x5DEECE66Dull;
  host_rng_ = options_.faults.seed;
  thread_ = std::thread([this] { Run(); });
}

FaceBoardEmulator::~FaceBoardEmulator() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void FaceBoardEmulator::Disconnect() {
  disconnect_requested_ = true;
  // The thread closes the pty within one loop pass (about a millisecond).
  for (int i = 0; i < 2000; ++i) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (disconnect_time_ || !thread_.joinable()) return;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

std::optional<Clock::time_point> FaceBoardEmulator::disconnect_time() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return disconnect_time_;
}

face_firmware FaceBoardEmulator::firmware() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fw_;
}

FaceEmulatorStats FaceBoardEmulator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  FaceEmulatorStats s = stats_;
  s.board_parser = fw_.parser.stats;
  return s;
}

std::vector<ReceivedTargets> FaceBoardEmulator::received_targets() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return targets_;
}

void FaceBoardEmulator::OnBoardWrite(void* ctx, const uint8_t* data, size_t n) {
  auto* self = static_cast<FaceBoardEmulator*>(ctx);
  self->board_out_.insert(self->board_out_.end(), data, data + n);
}

void FaceBoardEmulator::OnHostFrame(void* ctx, const face_frame* frame) {
  auto* self = static_cast<FaceBoardEmulator*>(ctx);
  if (frame->type != FACE_MSG_SET_TARGETS) return;
  face_set_targets msg{};
  if (face_unpack_set_targets(frame->payload, frame->length, &msg) != 0) return;
  if (self->targets_.size() >= self->options_.target_log_capacity) return;
  ReceivedTargets r;
  r.seq = frame->seq;
  r.board_ms = self->fw_.now_ms;
  r.counts.assign(msg.targets, msg.targets + msg.count);
  self->targets_.push_back(std::move(r));
}

void FaceBoardEmulator::OnCleanHostFrame(void* ctx, const face_frame*) {
  auto* self = static_cast<FaceBoardEmulator*>(ctx);
  ++self->stats_.host_frames;
  if (self->host_damage_) ++self->stats_.host_frames_damaged;
  self->host_damage_ = false;
}

void FaceBoardEmulator::OnCleanBoardFrame(void* ctx, const face_frame*) {
  auto* self = static_cast<FaceBoardEmulator*>(ctx);
  ++self->stats_.board_frames;
  if (self->board_damage_) ++self->stats_.board_frames_damaged;
  self->board_damage_ = false;
}

bool FaceBoardEmulator::Inject(uint8_t* byte, bool* dropped, uint64_t* rng) {
  const FaceFaultOptions& f = options_.faults;
  *dropped = false;
  if (f.drop > 0.0 && Uniform(rng) < f.drop) {
    *dropped = true;
    ++stats_.bytes_dropped;
    return true;
  }
  if (f.corrupt > 0.0 && Uniform(rng) < f.corrupt) {
    *byte = static_cast<uint8_t>(*byte ^ static_cast<uint8_t>(1 + SplitMix64(rng) % 255));
    ++stats_.bytes_corrupted;
    return true;
  }
  return false;
}

void FaceBoardEmulator::CloseLocked() {
  // The time is taken first: the host may see the hang-up before CloseMaster() returns.
  disconnect_time_ = Clock::now();
  pty_.CloseMaster();
}

void FaceBoardEmulator::Run() {
  const double byte_s = options_.baud > 0 ? 10.0 / options_.baud : 0.0;
  const auto byte_time =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(byte_s));
  const auto delay = std::chrono::milliseconds(options_.faults.delay_ms);
  // Wire credit in bytes: time since the last pass divided by the byte time. Credit the host
  // did not use (the pty ran empty) is lost, as idle line time is; while the host has a backlog
  // the credit is kept exactly, so the rate is the line speed however the loop jitters.
  constexpr double kMaxCredit = 4096.0;
  double credit = 0.0;
  Clock::time_point last_credit = Clock::now();
  Clock::time_point tx_free = Clock::now();
  std::deque<TimedByte> to_board;
  std::deque<TimedByte> to_host;
  std::vector<uint8_t> buffer(512);
  std::vector<uint8_t> due;
  constexpr size_t kMaxQueuedToHost = 4096;

  while (!stop_) {
    const Clock::time_point now = Clock::now();
    const int master = pty_.master_fd();
    {
      const double since_start = std::chrono::duration<double>(now - start_).count();
      const bool timed_out = options_.faults.disconnect_after_s > 0.0 &&
                             since_start >= options_.faults.disconnect_after_s;
      if (disconnect_requested_ || timed_out) {
        std::lock_guard<std::mutex> lock(mutex_);
        CloseLocked();
        return;
      }
    }

    // Host → board: read at most what the wire carried since the last pass.
    size_t allowance = buffer.size();
    if (byte_s > 0.0) {
      credit = std::min(kMaxCredit,
                        credit + std::chrono::duration<double>(now - last_credit).count() / byte_s);
      allowance = std::min(buffer.size(), static_cast<size_t>(credit));
    }
    last_credit = now;
    bool backlog = false;
    if (allowance > 0) {
      const ssize_t n = ::read(master, buffer.data(), allowance);
      const size_t got = n > 0 ? static_cast<size_t>(n) : 0;
      backlog = got == allowance;
      if (byte_s > 0.0) credit = backlog ? credit - static_cast<double>(got) : 0.0;
      if (got > 0) {
        std::lock_guard<std::mutex> lock(mutex_);
        stats_.bytes_from_host += got;
        for (size_t i = 0; i < got; ++i) {
          uint8_t b = buffer[i];
          bool dropped = false;
          if (Inject(&b, &dropped, &host_rng_)) host_damage_ = true;
          face_parser_push(&clean_host_, buffer[i], &FaceBoardEmulator::OnCleanHostFrame, this);
          if (!dropped) to_board.push_back({now + delay, b});
        }
      }
    } else {
      backlog = true;
    }

    // The board: bytes that are due, then the clock.
    const uint32_t now_ms = static_cast<uint32_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(now - start_).count());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      due.clear();
      while (!to_board.empty() && to_board.front().due <= now) {
        due.push_back(to_board.front().byte);
        to_board.pop_front();
      }
      face_fw_receive(&fw_, due.data(), due.size(), now_ms);
      face_fw_tick(&fw_, now_ms);
      // Board → host: serialised on the wire at the line speed, then delayed.
      for (const uint8_t clean : board_out_) {
        uint8_t b = clean;
        bool dropped = false;
        if (Inject(&b, &dropped, &board_rng_)) board_damage_ = true;
        face_parser_push(&clean_board_, clean, &FaceBoardEmulator::OnCleanBoardFrame, this);
        tx_free = std::max(tx_free, now) + byte_time;
        if (!dropped) to_host.push_back({tx_free + delay, b});
      }
      board_out_.clear();
      // Nobody reading: a UART loses what it cannot send; keep at most a few frames queued.
      while (to_host.size() > kMaxQueuedToHost) to_host.pop_front();
    }
    due.clear();
    while (!to_host.empty() && to_host.front().due <= now) {
      due.push_back(to_host.front().byte);
      to_host.pop_front();
    }
    if (!due.empty()) {
      const ssize_t n = ::write(master, due.data(), due.size());
      const size_t written = n > 0 ? static_cast<size_t>(n) : 0;
      // What the pty did not take goes back to the front of the queue.
      for (size_t i = due.size(); i > written; --i) to_host.push_front({now, due[i - 1]});
      std::lock_guard<std::mutex> lock(mutex_);
      stats_.bytes_to_host += written;
    }

    // Sleep until the wire has carried a few more bytes, or until the host writes.
    if (backlog || !to_board.empty() || !to_host.empty()) {
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    } else {
      pollfd pfd{master, POLLIN, 0};
      (void)::poll(&pfd, 1, 1);
    }
  }
}

}  // namespace rehearse::hardware
