// `rehearse emulate joints`: a joint controller on UDP, answering the protocol of
// hardware/joint_controller/PROTOCOL.md with a first-order servo model or the Bullet world.
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "apps/commands.h"
#include "apps/robot_options.h"
#include "hardware/emulators/joint_controller_emulator.h"
#include "hardware/emulators/joint_first_order_model.h"
#include "sim/sim_joint_device.h"

namespace rehearse::apps {
namespace {

volatile std::sig_atomic_t g_emulator_stop = 0;

void OnEmulatorSignal(int signal_number) { g_emulator_stop = signal_number; }

struct EmulateJointsArgs {
  std::string listen = "127.0.0.1:9870";
  std::string robot = DefaultRobotPath();
  RobotFlags robot_flags;
  std::string model = "first-order";
  double time_constant_s = 0.02;
  double physics_rate_hz = 500.0;
  double host_timeout_ms = 200.0;
  double drop = 0.0;
  double reorder = 0.0;
  double silent_after_s = -1.0;
  double fault_after_s = -1.0;
  uint64_t seed = 1;
};

int RunEmulateJoints(const EmulateJointsArgs& args) {
  hardware::JointEmulatorOptions options;
  options.listen = hardware::ParseHostPort(args.listen, "--listen");
  options.host_timeout_s = args.host_timeout_ms / 1000.0;
  options.drop_probability = args.drop;
  options.reorder_probability = args.reorder;
  options.silent_after_s = args.silent_after_s;
  options.fault_after_s = args.fault_after_s;
  options.seed = args.seed;
  const core::LoadedRobot loaded = args.robot_flags.Load(args.robot);
  const core::RobotModel& model = *loaded.model;
  const std::vector<std::string> joints = model.position_names();
  std::unique_ptr<core::JointDeviceModel> device;
  if (args.model == "first-order") {
    device = std::make_unique<hardware::JointFirstOrderModel>(model, joints, args.time_constant_s);
  } else if (args.model == "bullet") {
    sim::SimJointDeviceOptions sim_options;
    sim_options.dt_s = 1.0 / args.physics_rate_hz;
    device = std::make_unique<sim::SimJointDevice>(model, joints, sim_options);
  } else {
    throw std::invalid_argument("--model: expected first-order or bullet, found '" + args.model +
                                "'");
  }
  hardware::JointControllerEmulator emulator(std::move(device), options);
  emulator.Bind();

  g_emulator_stop = 0;
  struct sigaction action {};
  action.sa_handler = OnEmulatorSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::printf("joint controller emulator (%s, %zu joints of %s) listening on udp://%s:%u\n",
              args.model.c_str(), joints.size(), model.name().c_str(), options.listen.host.c_str(),
              static_cast<unsigned>(emulator.port()));
  std::printf("Ctrl-C or SIGTERM stops it\n");
  std::fflush(stdout);
  emulator.Run([] { return g_emulator_stop == 0; });
  const hardware::JointEmulatorStats stats = emulator.stats();
  std::printf(
      "stopped: %lld commands, %lld heartbeats, %lld replies sent (%lld dropped, %lld "
      "reordered), %lld bad packets, %lld host timeouts, %lld overruns\n",
      static_cast<long long>(stats.commands), static_cast<long long>(stats.heartbeats),
      static_cast<long long>(stats.replies_sent), static_cast<long long>(stats.replies_dropped),
      static_cast<long long>(stats.replies_reordered), static_cast<long long>(stats.bad_packets),
      static_cast<long long>(stats.host_timeouts), static_cast<long long>(stats.overruns));
  return 0;
}

}  // namespace

void AddEmulateJointsCommand(CLI::App& emulate) {
  auto args = std::make_shared<EmulateJointsArgs>();
  CLI::App* command =
      emulate.add_subcommand("joints",
                             "Emulate the humanoid's joint controller on UDP (the protocol of "
                             "hardware/joint_controller/PROTOCOL.md) until Ctrl-C or SIGTERM.");
  command->add_option("--listen", args->listen, "HOST:PORT to listen on (PORT 0: any free port)")
      ->default_str(args->listen);
  command->add_option("--robot", args->robot, "Robot URDF")->default_str(args->robot);
  args->robot_flags.Add(command);
  command->add_option("--model", args->model, "first-order or bullet")->default_str(args->model);
  command
      ->add_option("--time-constant", args->time_constant_s, "First-order servo time constant (s)")
      ->default_val(args->time_constant_s)
      ->check(CLI::Range(1e-4, 10.0));
  command
      ->add_option("--host-timeout-ms", args->host_timeout_ms,
                   "Hold position and flag a fault after this long without a host message")
      ->default_val(args->host_timeout_ms)
      ->check(CLI::Range(1.0, 60000.0));
  command->add_option("--drop", args->drop, "Probability of dropping a reply to a command")
      ->check(CLI::Range(0.0, 1.0));
  command
      ->add_option("--reorder", args->reorder, "Probability of sending a reply after the next one")
      ->check(CLI::Range(0.0, 1.0));
  command->add_option("--silent-after", args->silent_after_s,
                      "Stop answering this long after the first host message (s)");
  command->add_option("--fault-after", args->fault_after_s,
                      "Report a device fault from this long after the first host message (s)");
  command->add_option("--seed", args->seed, "Seed of the fault injection")->default_val(args->seed);
  command->callback([args] {
    SetSelected([args] { return ReportErrors([args] { return RunEmulateJoints(*args); }); });
  });
}

}  // namespace rehearse::apps
