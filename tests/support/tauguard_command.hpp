#pragma once
/// \file
/// `tauguard ARGS` as a user runs it, for the tests of the command line: the real binary of this
/// build (TAUGUARD_BINARY_DIR, a compile definition of the test), through /bin/sh, its exit
/// code, standard output and standard error (kept apart, through a temporary file).

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace tauguard::test {

struct CommandResult {
  int code = -1;         ///< exit code (128 + signal if killed)
  std::string out, err;  ///< standard output, standard error
};

/// The whole text of the file at \p path ("" if it cannot be read).
inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A path in the temporary folder private to this test process: PREFIX_PID_NAME.
inline std::string tempPath(const std::string& prefix, const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (prefix + "_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// Runs `tauguard ARGS` (the tests build \p args from fixed words and paths) with \p stdin_line
/// and a newline on its standard input when not empty.
inline CommandResult runTauguard(const std::string& args, const std::string& stdin_line = "") {
  std::string err_path =
      (std::filesystem::temp_directory_path() / "tauguard_test_stderr_XXXXXX").string();
  const int fd = ::mkstemp(err_path.data());
  if (fd < 0) return {};
  ::close(fd);
  std::string cmd = std::string(TAUGUARD_BINARY_DIR) + "/tauguard " + args + " 2>" + err_path;
  if (!stdin_line.empty()) cmd = "printf '%s\\n' '" + stdin_line + "' | " + cmd;
  CommandResult r;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    std::array<char, 4096> buf{};
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
    const int status = ::pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  r.err = readFile(err_path);
  std::error_code ec;
  std::filesystem::remove(err_path, ec);
  return r;
}

}  // namespace tauguard::test
