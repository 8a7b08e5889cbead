// A child process for multi-process tests: started with posix_spawn, its
// output sent to a file, and never left behind (the destructor stops it and
// removes the file).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace tandem::testing {

class ChildProcess {
 public:
  // Starts `argv[0]` (a path) with `argv`; stdout and stderr go to `log_path`.
  // `extra_env` entries ("NAME=value") are added to the environment.
  ChildProcess(std::vector<std::string> argv, std::string log_path, std::vector<std::string> extra_env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  // Sends `signo` (SIGTERM by default).
  void signal(int signo);
  // Waits for the exit; the exit code, 128 + signal if killed, or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM, wait up to `grace`, then SIGKILL. Returns the exit status as wait().
  std::optional<int> stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  // Everything the child printed so far.
  std::string output() const;
  const std::string& log_path() const { return log_path_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string log_path_;
};

// Path of an executable built next to the tests (CMake passes the directory).
std::string built_executable(const std::string& relative_path);

// Waits until the child's output matches `pattern` (polling it) and returns
// the pattern's first group; nullopt after `timeout`.
std::optional<std::string> wait_for_output(const ChildProcess& child, const std::string& pattern,
                                           std::chrono::milliseconds timeout);

// The port sim_node serves the Otter's interface on ("emulated on
// 127.0.0.1:<port>" in its log), once it does; nullopt after `timeout`.
std::optional<std::string> emulated_otter_port(const ChildProcess& sim, std::chrono::milliseconds timeout);

}  // namespace tandem::testing
