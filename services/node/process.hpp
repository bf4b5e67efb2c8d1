#pragma once
/// \file
/// Starting and stopping tauguard's processes as separate OS processes (demo, tests).

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace tauguard::node {

struct ChildProcess {
  std::string name;
  pid_t pid = -1;
  int exit_code = -1;  ///< after wait: exit status, or 128 + signal
  bool running() const;
};

/// Starts \p argv (argv[0]: the executable path) with stdout and stderr appended to
/// \p log_path ("" keeps the parent's) and \p env_extra ("NAME=value") added to the environment.
/// \throws std::runtime_error if fork/exec fails (the exec error is reported through a pipe).
ChildProcess spawnProcess(const std::string& name, const std::vector<std::string>& argv,
                          const std::string& log_path,
                          const std::vector<std::string>& env_extra = {});

/// Sends \p signal, then waits up to \p timeout for the exit; SIGKILL after that.
/// Returns the exit code (128 + signal if killed by one).
int stopProcess(ChildProcess& child, int signal, std::chrono::milliseconds timeout);

/// Waits up to \p timeout for the child to exit on its own; false if still running.
bool waitProcess(ChildProcess& child, std::chrono::milliseconds timeout);

/// The folder holding the running executable (to find the sibling tauguard_* programs).
std::string executableDir();

}  // namespace tauguard::node
