// SPDX-License-Identifier: Apache-2.0
// The experiment's output directory (docs/experiment.md): experiment.json (the manifest),
// piles/pile-NNNNN.json (each pile once generated), rows/pile-NNNNN.csv (each pile's rows, written
// when the pile is done: resuming skips those piles), and the report (results.csv, table1.md,
// plots), written once every pile of the shard is done.

#include "adom/experiment.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "adom/generator.h"
#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "adom/v1/experiment.pb.h"

namespace adom {
namespace fs = std::filesystem;
namespace {

std::string pile_name(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "pile-%05d", k);
  return buf;
}
std::string pile_path(const std::string& dir, int k) {
  return dir + "/piles/" + pile_name(k) + ".json";
}
std::string rows_path(const std::string& dir, int k) {
  return dir + "/rows/" + pile_name(k) + ".csv";
}

// Written under a temporary name and renamed, so an interrupted run never leaves half a file
// that a resume would trust.
Result<bool> write_atomically(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  if (auto w = write_text_file(tmp, text); !w) return w;
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Error{"cannot write " + path + ": " + ec.message()};
  return true;
}

// "key=value" with the shortest text that reads back as the same double.
std::string key_value(const std::string& key, double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return key + "=" + std::string(buf, r.ptr);
}

v1::ExperimentManifest manifest_of(const ExperimentSpec& spec) {
  v1::ExperimentManifest m;
  m.set_seed(spec.seed);
  m.set_piles(spec.piles);
  for (const SelectorChoice& s : spec.selectors) {
    m.add_selectors(s.name);
    for (const auto& [key, value] : s.params) m.add_params(s.name + "." + key_value(key, value));
  }
  for (Knowledge k : spec.knowledge) m.add_knowledge(to_string(k));
  m.set_min_objects(spec.min_objects);
  m.set_max_objects(spec.max_objects);
  m.set_timing(spec.timing);
  m.set_hidden_contacts_known(spec.hidden_contacts_known);
  m.set_shard(spec.shard);
  m.set_shards(spec.shards);
  m.set_engine(spec.physics.engine);
  for (const auto& [key, value] : physics_param_list(spec.physics))
    m.add_physics(key_value(key, value));
  return m;
}

Result<v1::ExperimentManifest> read_manifest(const std::string& dir) {
  const auto text = read_text_file(dir + "/experiment.json");
  if (!text) return Error{dir + " is not an experiment directory: " + text.error()};
  v1::ExperimentManifest m;
  if (auto p = io::parse_json(*text, m); !p) return Error{dir + "/experiment.json: " + p.error()};
  return m;
}

// The spec a manifest describes, as far as the report needs it.
ExperimentSpec spec_of(const v1::ExperimentManifest& m) {
  ExperimentSpec spec;
  spec.seed = m.seed();
  spec.piles = m.piles();
  spec.selectors.clear();
  for (const std::string& s : m.selectors()) spec.selectors.push_back({s, {}});
  spec.knowledge.clear();
  for (const std::string& k : m.knowledge())
    spec.knowledge.push_back(knowledge_from_string(k).value());
  spec.min_objects = m.min_objects();
  spec.max_objects = m.max_objects();
  spec.timing = m.timing();
  spec.hidden_contacts_known = m.hidden_contacts_known();
  spec.physics.engine = m.engine();
  return spec;
}

bool same_experiment(v1::ExperimentManifest a, v1::ExperimentManifest b) {
  a.clear_shard(), b.clear_shard();
  return a.SerializeAsString() == b.SerializeAsString();
}

Result<Scene> load_or_make_pile(const ExperimentSpec& spec, const std::string& dir, int k) {
  const std::string path = pile_path(dir, k);
  if (fs::exists(path)) return load_scene(path);
  Scene pile;
  if (!spec.piles_from.empty()) {
    auto loaded = load_scene(pile_path(spec.piles_from, k));
    if (!loaded) return Error{"--piles-from: " + loaded.error()};
    pile = std::move(loaded).value();
  } else {
    PileSpec p;
    p.seed = pile_seed(spec.seed, k);
    p.min_objects = spec.min_objects;
    p.max_objects = spec.max_objects;
    auto made = generate_pile(p, spec.physics);
    if (!made) return Error{made.error()};
    if (!made->rest)
      spdlog::warn("pile {} (seed {}) did not come to rest when generated", k, p.seed);
    pile = std::move(made->pile);
  }
  if (auto w = write_atomically(path, scene_to_json(pile)); !w) return Error{w.error()};
  return pile;
}

Result<std::vector<ResultRow>> read_rows(const std::string& path) {
  const auto text = read_text_file(path);
  if (!text) return Error{text.error()};
  auto rows = rows_from_csv(*text);
  if (!rows) return Error{path + ": " + rows.error()};
  return rows;
}

Result<bool> write_report(const std::string& dir, const std::vector<ResultRow>& rows,
                          const ExperimentSpec& spec) {
  if (auto w = write_atomically(dir + "/results.csv", rows_to_csv(rows)); !w) return w;
  if (auto w = write_atomically(dir + "/table1.md", table1_markdown(rows, spec)); !w) return w;
  // Shards may run where gnuplot is not installed (the slim container); `merge` draws them later.
  if (auto p = write_plots(dir, rows, spec); !p) spdlog::warn("no plots: {}", p.error());
  return true;
}

Result<bool> prepare(const std::string& dir, const v1::ExperimentManifest& manifest) {
  if (dir.find('\'') != std::string::npos)
    return Error{"the output directory's name must not contain a quote"};
  std::error_code ec;
  fs::create_directories(dir + "/piles", ec);
  if (!ec) fs::create_directories(dir + "/rows", ec);
  if (ec) return Error{"cannot create " + dir + ": " + ec.message()};
  if (fs::exists(dir + "/experiment.json")) {
    auto existing = read_manifest(dir);
    if (!existing) return Error{existing.error()};
    if (!same_experiment(*existing, manifest) || existing->shard() != manifest.shard())
      return Error{dir + " holds a different experiment (see its experiment.json: engine " +
                   existing->engine() + "); use another --out"};
    return true;
  }
  return write_atomically(dir + "/experiment.json", io::to_json(manifest));
}

}  // namespace

Result<ExperimentOutcome> run_experiment(const ExperimentSpec& spec, const std::string& dir,
                                         const ProgressMonitor& monitor) {
  if (auto e = spec.invalid_reason(); !e.empty()) return Error{e};
  if (!spec.piles_from.empty() && !fs::is_directory(spec.piles_from))
    return Error{"--piles-from: " + spec.piles_from + " is not a readable directory"};
  if (auto p = prepare(dir, manifest_of(spec)); !p) return Error{p.error()};

  std::vector<int> mine, todo;
  for (int k = 1; k <= spec.piles; ++k)
    if ((k - 1) % spec.shards == spec.shard) {
      mine.push_back(k);
      if (!fs::exists(rows_path(dir, k))) todo.push_back(k);
    }
  Progress progress{static_cast<int>(mine.size() - todo.size()), static_cast<int>(mine.size()),
                    static_cast<int>(mine.size() - todo.size()), 0.0};
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::optional<Error> failure;
  auto work = [&] {
    for (size_t i; !stop && (i = next++) < todo.size();) {
      const int k = todo[i];
      auto pile = load_or_make_pile(spec, dir, k);
      auto rows =
          pile ? run_trials(*pile, k, spec) : Result<std::vector<ResultRow>>(Error{pile.error()});
      auto written = rows ? write_atomically(rows_path(dir, k), rows_to_csv(*rows, false))
                          : Result<bool>(Error{rows.error()});
      std::lock_guard lock(mutex);
      if (!written) {
        if (!failure) failure = Error{"pile " + std::to_string(k) + ": " + written.error()};
        stop = true;
        continue;
      }
      ++progress.done;
      progress.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (monitor && !monitor(progress)) stop = true;
    }
  };
  const int threads = spec.threads > 0
                          ? spec.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  {
    std::vector<std::jthread> workers;
    for (int t = 0; t < threads; ++t) workers.emplace_back(work);
  }
  if (failure) return *failure;
  if (progress.done < progress.total) return ExperimentOutcome{progress.done, false};

  std::vector<ResultRow> rows;
  for (int k : mine) {
    auto part = read_rows(rows_path(dir, k));
    if (!part) return Error{part.error()};
    rows.insert(rows.end(), part->begin(), part->end());
  }
  if (auto w = write_report(dir, rows, spec); !w) return Error{w.error()};
  return ExperimentOutcome{progress.done, true};
}

Result<bool> merge_experiments(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) return Error{"name the shard directories to merge"};
  std::vector<v1::ExperimentManifest> manifests;
  for (const std::string& d : dirs) {
    auto m = read_manifest(d);
    if (!m) return Error{m.error()};
    if (!manifests.empty() && !same_experiment(manifests.front(), *m))
      return Error{d + " holds a different experiment from " + dirs.front() +
                   (m->engine() != manifests.front().engine()
                        ? " (engine " + m->engine() + " vs " + manifests.front().engine() + ")"
                        : std::string())};
    manifests.push_back(std::move(m).value());
  }
  v1::ExperimentManifest merged = manifests.front();
  merged.set_shard(0);
  merged.set_shards(1);
  if (auto p = prepare(out, merged); !p) return p;

  const ExperimentSpec spec = spec_of(merged);
  std::vector<ResultRow> rows;
  for (int k = 1; k <= spec.piles; ++k) {
    std::optional<std::string> found;
    for (const std::string& d : dirs)
      if (fs::exists(rows_path(d, k))) {
        if (found && d != *found)
          return Error{"pile " + std::to_string(k) + " is in both " + *found + " and " + d};
        found = d;
      }
    if (!found)
      return Error{"pile " + std::to_string(k) +
                   " is in none of the directories (a shard not finished?)"};
    auto part = read_rows(rows_path(*found, k));
    if (!part) return Error{part.error()};
    rows.insert(rows.end(), part->begin(), part->end());
    if (*found != out) {
      std::error_code ec;
      fs::copy_file(rows_path(*found, k), rows_path(out, k), fs::copy_options::overwrite_existing,
                    ec);
      if (!ec && fs::exists(pile_path(*found, k)))
        fs::copy_file(pile_path(*found, k), pile_path(out, k), fs::copy_options::overwrite_existing,
                      ec);
      if (ec)
        return Error{"cannot copy pile " + std::to_string(k) + " into " + out + ": " +
                     ec.message()};
    }
  }
  return write_report(out, rows, spec);
}

}  // namespace adom
