#pragma once

// The real `rehearse` binary as a child process, for CLI tests that run it beside other
// processes (emulators) and talk to it through signals and its output.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <regex>
#include <string>
#include <vector>

namespace rehearse::apps::testing {

/// The binary under test.
inline std::string Binary() { return std::string(REHEARSE_BINARY_DIR) + "/bin/rehearse"; }

/// A child process with its stdout and stderr on one pipe; killed when destroyed.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int fds[2];
    if (::pipe(fds) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::dup2(fds[1], STDERR_FILENO);
      ::close(fds[0]);
      ::close(fds[1]);
      std::vector<char*> argv;
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) ::close(fd_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Reads output until `pattern` matches or `timeout_ms` passes; returns the match's group 1.
  std::string WaitFor(const std::regex& pattern, int timeout_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    std::smatch match;
    while (!std::regex_search(output_, match, pattern)) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0 || !ReadSome(static_cast<int>(left))) return "";
    }
    return match.size() > 1 ? match[1].str() : match[0].str();
  }
  void Signal(int signal_number) { ::kill(pid_, signal_number); }
  // Waits for exit (killing it after timeout_ms) and returns its exit code (-1 if killed).
  int Wait(int timeout_ms) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        reaped_ = true;
        return -1;
      }
      ReadSome(10);
    }
    reaped_ = true;
    while (ReadSome(0)) {
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  const std::string& output() const { return output_; }

 private:
  bool ReadSome(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    std::array<char, 4096> buffer{};
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n <= 0) return false;
    output_.append(buffer.data(), static_cast<size_t>(n));
    return true;
  }
  pid_t pid_ = -1;
  int fd_ = -1;
  bool reaped_ = false;
  std::string output_;
};

/// What a finished run printed and returned.
struct RunResult {
  int exit_code = -1;
  std::string output;
};

/// Runs `rehearse ARGS...` to its end (killed after timeout_ms: exit code −1).
inline RunResult Rehearse(const std::vector<std::string>& args, int timeout_ms = 60000) {
  std::vector<std::string> argv = {Binary()};
  argv.insert(argv.end(), args.begin(), args.end());
  Child child(argv);
  RunResult run;
  run.exit_code = child.Wait(timeout_ms);
  run.output = child.output();
  return run;
}

}  // namespace rehearse::apps::testing
