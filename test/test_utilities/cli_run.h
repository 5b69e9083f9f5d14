// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs the `adom` binary (or any command) the way a script does: stdout, stderr and the exit
// code.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "adom/scene_io.h"

namespace adom::testing {

struct CliRun {
  int code;
  std::string out, err;
};

/// This test process's scratch folder, removed when the process exits (it used to be left
/// behind, one per test process).
inline std::filesystem::path scratch() {
  static const auto name = [] {
    return std::filesystem::temp_directory_path() / ("adom_cli_test_" + std::to_string(getpid()));
  };
  static const bool cleaned_at_exit = [] {
    return std::atexit([] {
             std::error_code ec;
             std::filesystem::remove_all(name(), ec);
           }) == 0;
  }();
  (void)cleaned_at_exit;
  const auto dir = name();
  std::filesystem::create_directories(dir);
  return dir;
}

/// A shell command's stdout, stderr and exit code.
inline CliRun run(const std::string& command) {
  const auto err_file = scratch() / "stderr.txt";
  const std::string cmd = command + " 2>" + err_file.string();
  CliRun r{0, "", ""};
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = *read_text_file(err_file.string());
  return r;
}

inline CliRun adom(const std::string& args) { return run(std::string(ADOM_CLI) + " " + args); }

}  // namespace adom::testing
