// `rehearse emulate DEVICE`: runs a device emulator until Ctrl-C/SIGTERM. Each device is one
// Add...() function below, registered in AddEmulateCommand().
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "apps/commands.h"
#include "apps/robot_options.h"
#include "core/face/servo_spec.h"
#include "hardware/emulators/face_board_emulator.h"
#include "hardware/face_board/servo_table.h"

namespace rehearse::apps {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int signal_number) { g_stop_signal = signal_number; }

// Ctrl-C and SIGTERM end the emulator cleanly: the main loop sees the flag, the destructor
// stops the device thread and closes the pty.
void InstallStopHandlers() {
  g_stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::string BionicHeadFile(const char* name) {
  return std::string(REHEARSE_ASSET_DIR) + "/robots/bionic_head25/" + name;
}

struct FaceArgs {
  bool pty = false;
  std::string servos = BionicHeadFile("servos.yaml");
  std::string robot = BionicHeadFile("bionic_head25.urdf");
  RobotFlags robot_flags;
  int baud = 115200;
  int watchdog_ms = FACE_DEFAULT_WATCHDOG_MS;
  int telemetry_ms = FACE_DEFAULT_TELEMETRY_MS;
  double drop = 0.0;
  double corrupt = 0.0;
  int delay_ms = 0;
  double disconnect_after_s = 0.0;
  uint32_t seed = 1;
};

std::string FaultText(const FaceArgs& a) {
  std::string text;
  char buffer[96];
  if (a.drop > 0) {
    std::snprintf(buffer, sizeof(buffer), " drop %g", a.drop);
    text += buffer;
  }
  if (a.corrupt > 0) {
    std::snprintf(buffer, sizeof(buffer), " corrupt %g", a.corrupt);
    text += buffer;
  }
  if (a.delay_ms > 0) text += " delay " + std::to_string(a.delay_ms) + " ms";
  if (a.disconnect_after_s > 0) {
    std::snprintf(buffer, sizeof(buffer), " disconnect after %g s", a.disconnect_after_s);
    text += buffer;
  }
  if (text.empty()) return " none";
  return text + " (seed " + std::to_string(a.seed) + ")";
}

int RunEmulateFace(const FaceArgs& args) {
  hardware::FaceEmulatorOptions options;
  // The head model tells prismatic servos (m on the wire) from revolute ones and bounds the
  // ranges; with --robot "" the spec is read alone.
  std::shared_ptr<const core::RobotModel> head;
  if (!args.robot.empty()) head = args.robot_flags.Load(args.robot).model;
  const core::RobotModel* model = head.get();
  options.servos = hardware::FaceServosFromSpec(core::LoadServoSpec(args.servos, model), model);
  options.baud = args.baud;
  options.watchdog_ms = args.watchdog_ms;
  options.telemetry_period_ms = args.telemetry_ms;
  options.faults.drop = args.drop;
  options.faults.corrupt = args.corrupt;
  options.faults.delay_ms = args.delay_ms;
  options.faults.disconnect_after_s = args.disconnect_after_s;
  options.faults.seed = args.seed;
  InstallStopHandlers();
  hardware::FaceBoardEmulator emulator(options);

  // The path alone on the first line, for scripts; then what runs behind it.
  std::printf("%s\n", emulator.pty_path().c_str());
  std::printf(
      "face board emulator: %zu servos (%s), %s, watchdog %d ms, telemetry every %d ms; "
      "faults:%s. Open it as serial:%s; Ctrl-C stops.\n",
      options.servos.size(), args.servos.c_str(),
      args.baud > 0 ? (std::to_string(args.baud) + " baud on the emulated wire").c_str()
                    : "wire speed not emulated",
      args.watchdog_ms, args.telemetry_ms, FaultText(args).c_str(), emulator.pty_path().c_str());
  std::fflush(stdout);

  const bool live = ::isatty(STDERR_FILENO) != 0;
  auto next_status = std::chrono::steady_clock::now();
  while (g_stop_signal == 0 && !emulator.disconnect_time()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (live && std::chrono::steady_clock::now() >= next_status) {
      next_status += std::chrono::seconds(1);
      const hardware::FaceEmulatorStats s = emulator.stats();
      const face_firmware fw = emulator.firmware();
      static const char* kModes[] = {"idle", "running", "watchdog", "estop hold", "estop limp"};
      std::fprintf(stderr, "\r%s: %u frames in, %u CRC errors, %u resyncs, %llu bytes out   ",
                   fw.mode < 5 ? kModes[fw.mode] : "?", s.board_parser.frames,
                   s.board_parser.crc_errors, s.board_parser.resyncs,
                   static_cast<unsigned long long>(s.bytes_to_host));
    }
  }
  if (live) std::fprintf(stderr, "\n");
  const hardware::FaceEmulatorStats s = emulator.stats();
  const face_firmware fw = emulator.firmware();
  if (emulator.disconnect_time()) {
    std::printf("disconnected (--disconnect-after %g s): pty closed\n", args.disconnect_after_s);
  } else {
    std::printf("stopped by %s\n", g_stop_signal == SIGINT ? "SIGINT" : "SIGTERM");
  }
  std::printf(
      "host frames %u accepted, %u CRC errors, %u framing errors, %u resyncs, %llu lost (sequence "
      "gaps); watchdog trips %u; wire: %llu bytes in, %llu out, %llu dropped, %llu corrupted\n",
      s.board_parser.frames, s.board_parser.crc_errors, s.board_parser.framing_errors,
      s.board_parser.resyncs, static_cast<unsigned long long>(fw.lost_frames),
      static_cast<unsigned>(fw.watchdog_trips), static_cast<unsigned long long>(s.bytes_from_host),
      static_cast<unsigned long long>(s.bytes_to_host),
      static_cast<unsigned long long>(s.bytes_dropped),
      static_cast<unsigned long long>(s.bytes_corrupted));
  return 0;
}

void AddEmulateFace(CLI::App& emulate) {
  auto args = std::make_shared<FaceArgs>();
  CLI::App* command = emulate.add_subcommand(
      "face",
      "The face board: its firmware core (the C code an STM32 runs) behind a pseudo-terminal, "
      "with optional fault injection on the emulated wire");
  command->add_flag("--pty", args->pty, "Serve on a new pseudo-terminal; its path is printed")
      ->required();
  command
      ->add_option("--servos", args->servos,
                   "Servo spec YAML (servos: [{id, joint, range, neutral, direction, pwm_us}], "
                   "as rehearse face reads it)")
      ->default_str(args->servos);
  command
      ->add_option("--robot", args->robot,
                   "Head URDF the servo spec is checked against (\"\": the spec alone)")
      ->default_str(args->robot);
  args->robot_flags.Add(command);
  command->add_option("--baud", args->baud, "Emulated line speed, 8N1 (0: not emulated)")
      ->default_val(115200)
      ->check(CLI::NonNegativeNumber);
  command->add_option("--watchdog-ms", args->watchdog_ms, "Host silence before the ramp to neutral")
      ->default_val(FACE_DEFAULT_WATCHDOG_MS)
      ->check(CLI::Range(20, 60000));
  command->add_option("--telemetry-ms", args->telemetry_ms, "Telemetry period")
      ->default_val(FACE_DEFAULT_TELEMETRY_MS)
      ->check(CLI::Range(5, 1000));
  command->add_option("--drop", args->drop, "Probability that a byte is lost, each way")
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--corrupt", args->corrupt, "Probability that a byte is altered, each way")
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--delay-ms", args->delay_ms, "Extra latency each way (ms)")
      ->check(CLI::Range(0, 10000));
  command
      ->add_option("--disconnect-after", args->disconnect_after_s,
                   "Close the pty after S seconds, as a pulled cable")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--seed", args->seed, "Seed of the fault draws")->default_val(1);
  command->callback([args] {
    SetSelected([args] { return ReportErrors([args] { return RunEmulateFace(*args); }); });
  });
}

}  // namespace

void AddEmulateCommand(CLI::App& app) {
  CLI::App* emulate = app.add_subcommand(
      "emulate", "Run a device emulator that hosts (and tests) talk to as to the real device");
  emulate->require_subcommand(1);
  AddEmulateFace(*emulate);
  AddEmulateJointsCommand(*emulate);
}

}  // namespace rehearse::apps
