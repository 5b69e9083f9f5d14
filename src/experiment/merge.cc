// SPDX-License-Identifier: Apache-2.0
// `adom experiment merge`: shard directories into one report. Everything is read and checked
// before anything is written, and a new output directory is built under a temporary name and
// renamed at the end, so a failed merge leaves no half-written output behind.

#include <unistd.h>

#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "adom/experiment.h"
#include "experiment/experiment_dir.h"

namespace adom {
namespace fs = std::filesystem;
using namespace experiment_dir;

namespace {

struct MergePlan {
  v1::ExperimentManifest manifest;    // the merged one: shard 0 of 1
  std::map<int, std::string> source;  // pile -> the directory holding its rows
};

Result<MergePlan> plan_merge(const std::vector<std::string>& dirs) {
  if (dirs.empty()) return Error{"name the shard directories to merge"};
  std::set<fs::path> seen;
  std::vector<v1::ExperimentManifest> manifests;
  for (const std::string& d : dirs) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(d, ec);
    if (!seen.insert(ec ? fs::path(d) : canonical).second)
      return Error{d + " is named twice: each shard directory once"};
    auto m = read_manifest(d);
    if (!m) return Error{m.error()};
    if (!manifests.empty())
      if (const std::string differs = experiment_difference(manifests.front(), *m);
          !differs.empty())
        return Error{d + " holds a different experiment from " + dirs.front() + " (" +
                     dirs.front() + " -> " + d + ": " + differs + ")"};
    manifests.push_back(std::move(m).value());
  }
  MergePlan plan;
  plan.manifest = manifests.front();
  plan.manifest.set_shard(0);
  plan.manifest.set_shards(1);
  for (int k = 1; k <= plan.manifest.piles(); ++k) {
    std::optional<std::string> found;
    for (const std::string& d : dirs)
      if (fs::exists(rows_path(d, k))) {
        if (found)
          return Error{"pile " + std::to_string(k) + " is in both " + *found + " and " + d};
        found = d;
      }
    if (!found)
      return Error{"pile " + std::to_string(k) +
                   " is in none of the directories (a shard not finished?)"};
    if (auto rows = check_rows(rows_path(*found, k), spec_of(plan.manifest)); !rows)
      return Error{rows.error()};
    plan.source[k] = *found;
  }
  return plan;
}

Result<bool> write_merge(const MergePlan& plan, const std::string& out) {
  if (auto p = prepare(out, plan.manifest); !p) return p;
  for (const auto& [k, dir] : plan.source) {
    std::error_code same;
    if (fs::equivalent(dir, out, same)) continue;
    std::error_code ec;
    fs::copy_file(rows_path(dir, k), rows_path(out, k), fs::copy_options::overwrite_existing, ec);
    if (!ec && fs::exists(pile_path(dir, k)))
      fs::copy_file(pile_path(dir, k), pile_path(out, k), fs::copy_options::overwrite_existing, ec);
    if (ec)
      return Error{"cannot copy pile " + std::to_string(k) + " into " + out + ": " + ec.message()};
  }
  std::vector<int> piles;
  for (const auto& [k, dir] : plan.source) piles.push_back(k);
  return write_report(out, piles, spec_of(plan.manifest));
}

}  // namespace

Result<bool> merge_experiments(const std::vector<std::string>& dirs, const std::string& out) {
  auto plan = plan_merge(dirs);
  if (!plan) return Error{plan.error()};
  // Into an existing directory (a shard's own, or a merge to redo) every copied file is whole
  // (each row file is complete) and the report is written last.
  if (fs::exists(out)) return write_merge(*plan, out);
  const std::string staging = out + ".merging-" + std::to_string(::getpid());
  auto written = write_merge(*plan, staging);
  std::error_code renamed, removed;
  if (written) fs::rename(staging, out, renamed);
  if (!written || renamed) {
    fs::remove_all(staging, removed);
    return written ? Error{"cannot create " + out + ": " + renamed.message()} : written;
  }
  return true;
}

}  // namespace adom
