// SPDX-License-Identifier: Apache-2.0
#pragma once
// The adom-server binary as a child process: started on a free loopback port, measured (threads,
// CPU, peak memory) through /proc, and stopped.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace adom::testing {

struct Child {
  pid_t pid = -1;
  int port = 0;
};

/// Starts adom-server and reads the port from its first line; its stderr goes to `log` if given.
inline Child spawn_server(const std::vector<std::string>& extra, const std::string& log = "") {
  int out[2];
  EXPECT_EQ(pipe(out), 0);
  Child c;
  c.pid = fork();
  if (c.pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    if (!log.empty()) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, STDERR_FILENO);
    }
    std::vector<std::string> args{ADOM_SERVER, "--listen", "127.0.0.1:0"};
    if (std::find(extra.begin(), extra.end(), "--log-level") == extra.end())
      args.insert(args.end(), {"--log-level", "warn"});
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out[1]);
  std::string line;
  char ch;
  while (read(out[0], &ch, 1) == 1 && ch != '\n') line += ch;
  close(out[0]);
  const auto colon = line.rfind(':');
  if (colon != std::string::npos) c.port = std::atoi(line.c_str() + colon + 1);
  return c;
}

/// The child's exit status, -1 when a signal ended it, -2 when it had to be killed after
/// `timeout_s`; `seconds` says how long it took.
inline int wait_exit(pid_t pid, double timeout_s, double& seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (seconds > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

/// Stops a spawned server with SIGTERM and expects it to exit 0 within 30 s.
inline void stop_server(const Child& server) {
  kill(server.pid, SIGTERM);
  double seconds = 0.0;
  EXPECT_EQ(wait_exit(server.pid, 30.0, seconds), 0);
}

/// CPU seconds (user + system) the process has used so far.
inline double cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));  // after "pid (name) "
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i)
    if (i == 14 || i == 15) ticks += std::stod(field);  // utime, stime
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// A line of /proc/PID/status as a number ("Threads", "VmHWM" in kB).
inline long proc_status(pid_t pid, const std::string& key) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1));
  return -1;
}

}  // namespace adom::testing
