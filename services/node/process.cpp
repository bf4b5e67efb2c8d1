#include "process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace tauguard::node {

bool ChildProcess::running() const {
  return pid > 0 && ::kill(pid, 0) == 0 && exit_code < 0;
}

ChildProcess spawnProcess(const std::string& name, const std::vector<std::string>& argv,
                          const std::string& log_path, const std::vector<std::string>& env_extra) {
  if (argv.empty()) throw std::runtime_error("spawn " + name + ": empty command");
  int status_pipe[2];
  if (::pipe2(status_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error("spawn " + name + ": pipe: " + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (const auto& e : env_extra) env_strings.push_back(e);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("spawn " + name + ": fork: " + std::strerror(errno));
  if (pid == 0) {
    ::close(status_pipe[0]);
    if (!log_path.empty()) {
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
    }
    ::setpgid(
        0,
        0);  // own process group: a terminal's Ctrl-C reaches the parent, which stops us in order
    ::execve(args[0], args.data(), envp.data());
    const int err = errno;
    (void)!::write(status_pipe[1], &err, sizeof err);
    ::_exit(127);
  }
  ::close(status_pipe[1]);
  int err = 0;
  const ssize_t n = ::read(status_pipe[0], &err, sizeof err);
  ::close(status_pipe[0]);
  if (n == sizeof err) {
    ::waitpid(pid, nullptr, 0);
    throw std::runtime_error("spawn " + name + ": " + argv[0] + ": " + std::strerror(err));
  }
  return {name, pid, -1};
}

namespace {
bool reap(ChildProcess& c, bool block) {
  int status = 0;
  const pid_t r = ::waitpid(c.pid, &status, block ? 0 : WNOHANG);
  if (r == c.pid) {
    c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  return false;
}
}  // namespace

bool waitProcess(ChildProcess& child, std::chrono::milliseconds timeout) {
  if (child.exit_code >= 0) return true;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (reap(child, false)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return reap(child, false);
}

int stopProcess(ChildProcess& child, int signal, std::chrono::milliseconds timeout) {
  if (child.pid <= 0) return -1;
  if (child.exit_code >= 0) return child.exit_code;
  ::kill(child.pid, signal);
  if (!waitProcess(child, timeout)) {
    ::kill(child.pid, SIGKILL);
    reap(child, true);
  }
  return child.exit_code;
}

std::string executableDir() {
  return std::filesystem::canonical("/proc/self/exe").parent_path().string();
}

}  // namespace tauguard::node
