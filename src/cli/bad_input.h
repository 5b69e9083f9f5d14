// SPDX-License-Identifier: Apache-2.0
#pragma once
// How the CLI's commands report a failure: thrown, caught once in main, exit code 2 for bad input
// (or the exit code of the core error's kind, adom/exit_codes.h).

#include <unistd.h>

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "adom/exit_codes.h"
#include "adom/result.h"

namespace adom::cli {

struct BadInput {
  std::string message;
  int exit_code = 2;
};

template <class T>
T need(Result<T> r) {
  if (!r) throw BadInput{r.error(), exit_code_of(r.code())};
  return std::move(r).value();
}

/// An x,y,z option (empty: not given); `flag` names it in the error.
inline std::optional<Eigen::Vector3d> vector_option(const std::vector<double>& v,
                                                    const char* flag) {
  if (v.empty()) return std::nullopt;
  if (v.size() != 3) throw BadInput{std::string(flag) + " takes x,y,z"};
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// Refuses an output path that cannot be written, before any work is done for it.
inline void check_writable(const std::string& path, const char* flag) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  std::error_code ec;
  const std::string cannot = std::string(flag) + ": cannot write " + path + ": ";
  if (fs::is_directory(path, ec)) throw BadInput{cannot + "it is a folder"};
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec)) throw BadInput{cannot + "no folder " + dir.string()};
  if (::access(dir.c_str(), W_OK) != 0) throw BadInput{cannot + "the folder is not writable"};
}

/// Makes `path` (and any missing parents) as a new folder for a command's output: one that exists
/// already (a folder, a file, a link, even a broken one), an empty path, or one that cannot be made
/// is refused with a sentence, so that no earlier output is overwritten.
inline void make_new_folder(const std::string& path, const char* flag) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty()) throw BadInput{std::string(flag) + " needs the name of a new folder"};
  const std::string cannot = std::string(flag) + ": cannot make the folder " + path + ": ";
  if (fs::symlink_status(path, ec).type() != fs::file_type::not_found)
    throw BadInput{ec ? cannot + ec.message() : cannot + "it exists already; give a new folder"};
  if (!fs::create_directories(path, ec) || ec)
    throw BadInput{cannot + (ec ? ec.message() : "it exists already")};
}

}  // namespace adom::cli
