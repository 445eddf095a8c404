#pragma once
// Running uav_sim as a child process from the app tests, and reading back what it wrote.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

struct ProcessOutcome {
  bool exited = false;  ///< exited normally (not killed by a signal)
  int code = -1;        ///< exit code when exited
  int signal = 0;       ///< terminating signal otherwise
};

/// Runs argv (argv[0] a path) and waits for it. A child still running after timeout_s is
/// killed by SIGALRM (alarm survives exec), so a hang fails the test rather than ctest.
/// stdout and stderr go to the given files when those are not empty, else to the test's own.
inline ProcessOutcome run_process(const std::vector<std::string>& argv, unsigned timeout_s,
                                  const std::filesystem::path& stdout_file = {},
                                  const std::filesystem::path& stderr_file = {}) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ProcessOutcome o;
  const pid_t pid = fork();
  if (pid < 0) return o;
  if (pid == 0) {
    if (!stdout_file.empty() && !std::freopen(stdout_file.c_str(), "w", stdout)) _exit(127);
    if (!stderr_file.empty() && !std::freopen(stderr_file.c_str(), "w", stderr)) _exit(127);
    alarm(timeout_s);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  o.exited = WIFEXITED(status);
  o.code = o.exited ? WEXITSTATUS(status) : -1;
  o.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return o;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
