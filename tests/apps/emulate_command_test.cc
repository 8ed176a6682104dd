// `rehearse emulate face --pty`: the real binary serves a pty, answers on it, and stops
// cleanly on SIGTERM or after --disconnect-after.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

extern char** environ;

namespace rehearse::apps {
namespace {

using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// The emulator as a child process with its stdout on a pipe.
class EmulatorProcess {
 public:
  explicit EmulatorProcess(const std::vector<std::string>& extra) {
    std::vector<std::string> args = {std::string(REHEARSE_BINARY_DIR) + "/bin/rehearse", "emulate",
                                     "face", "--pty"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (::pipe(fds) != 0) return;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    out_fd_ = fds[0];
  }
  ~EmulatorProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_fd_ >= 0) ::close(out_fd_);
  }
  // Reads stdout until `text` appears or `timeout_ms` passes.
  bool WaitFor(const std::string& text, int timeout_ms) {
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (output_.find(text) == std::string::npos && Clock::now() < end) {
      pollfd pfd{out_fd_, POLLIN, 0};
      if (::poll(&pfd, 1, 20) <= 0) continue;
      char buffer[512];
      const ssize_t n = ::read(out_fd_, buffer, sizeof(buffer));
      if (n <= 0) break;
      output_.append(buffer, static_cast<size_t>(n));
    }
    return output_.find(text) != std::string::npos;
  }
  // Waits for the exit; returns the exit code, or -1 on a timeout or a signal.
  int Wait(int timeout_ms) {
    const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
    while (Clock::now() < end) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        WaitFor("\x01never", 100);  // drain the rest of the output
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      ::usleep(10000);
    }
    return -1;
  }
  pid_t pid() const { return pid_; }
  const std::string& output() const { return output_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  bool exited_ = false;
  std::string output_;
};

// Opens the pty raw and waits for a TELEMETRY header (A5 5A 01 81).
bool SeesTelemetry(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return false;
  termios tio{};
  ::tcgetattr(fd, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(fd, TCSANOW, &tio);
  std::string bytes;
  const auto end = Clock::now() + std::chrono::seconds(2);
  const std::string header = "\xA5\x5A\x01\x81";
  while (bytes.find(header) == std::string::npos && Clock::now() < end) {
    pollfd pfd{fd, POLLIN, 0};
    if (::poll(&pfd, 1, 20) <= 0) continue;
    char buffer[256];
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n > 0) bytes.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return bytes.find(header) != std::string::npos;
}

TEST(EmulateCommand, ServesAPtyAndStopsCleanlyOnSigterm) {
  EmulatorProcess emulator({"--seed", "3"});
  ASSERT_GT(emulator.pid(), 0);
  ASSERT_TRUE(emulator.WaitFor("Ctrl-C stops", 5000)) << emulator.output();
  const std::string path = emulator.output().substr(0, emulator.output().find('\n'));
  EXPECT_THAT(path, HasSubstr("/dev/pts/"));
  EXPECT_TRUE(SeesTelemetry(path));
  ASSERT_EQ(::kill(emulator.pid(), SIGTERM), 0);
  EXPECT_EQ(emulator.Wait(3000), 0);
  EXPECT_THAT(emulator.output(), HasSubstr("stopped by SIGTERM"));
  EXPECT_THAT(emulator.output(), HasSubstr("host frames 0 accepted"));
}

TEST(EmulateCommand, DisconnectAfterEndsTheRun) {
  EmulatorProcess emulator({"--disconnect-after", "0.3", "--drop", "0.1"});
  ASSERT_GT(emulator.pid(), 0);
  EXPECT_EQ(emulator.Wait(5000), 0);
  EXPECT_THAT(emulator.output(), HasSubstr("faults: drop 0.1 disconnect after 0.3 s (seed 1)"));
  EXPECT_THAT(emulator.output(), HasSubstr("disconnected (--disconnect-after 0.3 s)"));
}

TEST(EmulateCommand, RefusesBadUsageWithExitCodeTwo) {
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--corrupt", "1.5"}, std::vector<std::string>{"--baud", "-1"},
        std::vector<std::string>{"--servos", "/nonexistent/servos.yaml"},
        std::vector<std::string>{"--watchdog-ms", "5"}}) {
    EmulatorProcess emulator(extra);
    ASSERT_GT(emulator.pid(), 0);
    EXPECT_EQ(emulator.Wait(5000), 2) << extra[0];
    if (extra[0] == "--servos") {
      EXPECT_THAT(emulator.output(), HasSubstr("/nonexistent/servos.yaml: cannot open"));
    }
  }
}

}  // namespace
}  // namespace rehearse::apps
