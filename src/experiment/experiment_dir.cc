// SPDX-License-Identifier: Apache-2.0
#include "experiment/experiment_dir.h"

#include <google/protobuf/util/message_differencer.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>

#include "adom/io/proto.h"
#include "adom/scene_io.h"
#include "adom/version.h"

namespace adom::experiment_dir {
namespace fs = std::filesystem;
namespace {

std::string pile_name(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "pile-%05d", k);
  return buf;
}
// "key=value" with the shortest text that reads back as the same double.
std::string key_value(const std::string& key, double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return key + "=" + std::string(buf, r.ptr);
}

}  // namespace

std::string pile_path(const std::string& dir, int k) {
  return dir + "/piles/" + pile_name(k) + ".json";
}
std::string rows_path(const std::string& dir, int k) {
  return dir + "/rows/" + pile_name(k) + ".csv";
}

Result<bool> write_atomically(const std::string& path, std::string_view text) {
  const std::string tmp = path + ".tmp";
  if (auto w = write_text_file(tmp, text); !w) return w;
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Error{"cannot write " + path + ": " + ec.message()};
  return true;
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
  if (spec.views != 1) m.set_views(spec.views);
  m.set_refine_poses(spec.refine_poses);
  m.set_shard(spec.shard);
  m.set_shards(spec.shards);
  m.set_engine(spec.physics.engine);
  m.set_piles_from(spec.piles_from);
  // The engines resolved, for piles this run generates: an empty list in a manifest is none (as
  // in those written before other engines certified by default).
  if (spec.piles_from.empty())
    for (const std::string& e : spec.certify.other_engines_for(spec.physics.engine))
      m.add_certify_engines(e);
  // Absent is no bound, as in the manifests written before there was one.
  if (spec.piles_from.empty() && spec.certify.other_creep > 0.0)
    m.set_certify_creep(spec.certify.other_creep);
  if (const std::string drop = spec.certify.drop_engine_for(spec.physics.engine);
      spec.piles_from.empty() && drop != spec.physics.engine)
    m.set_drop_engine(drop);
  for (const auto& [key, value] : physics_param_list(spec.physics))
    m.add_physics(key_value(key, value));
  if (spec.depth_noise != 0.0) m.set_depth_noise(spec.depth_noise);
  if (spec.uncertainty_pixels != kDefaultUncertaintyPixels)
    m.set_uncertainty_pixels(spec.uncertainty_pixels);
  if (spec.task) {
    m.set_task(to_string(*spec.task));
    m.clear_selectors();
    m.clear_params();
    for (const PlannerChoice& p : spec.planners) {
      m.add_planners(p.label());
      for (const auto& [key, value] : p.params)
        m.add_planner_params(p.label() + "." + key_value(key, value));
    }
    m.set_max_steps(spec.max_steps);
    if (spec.hands != 1) m.set_hands(spec.hands);  // absent: one hand, as every earlier run
  }
  return m;
}

v1::PileOrigin pile_origin_of(const v1::ExperimentManifest& source) {
  if (source.has_piles_origin()) return source.piles_origin();  // it read them from elsewhere too
  v1::PileOrigin o;
  o.set_seed(source.seed());
  o.set_piles(source.piles());
  o.set_min_objects(source.min_objects());
  o.set_max_objects(source.max_objects());
  o.set_engine(source.engine());
  o.mutable_physics()->CopyFrom(source.physics());
  o.mutable_certify_engines()->CopyFrom(source.certify_engines());
  o.set_drop_engine(source.drop_engine());
  if (source.has_certify_creep()) o.set_certify_creep(source.certify_creep());
  return o;
}

Result<v1::ExperimentManifest> read_manifest(const std::string& dir) {
  const auto text = read_text_file(dir + "/experiment.json");
  if (!text) return Error{dir + " is not an experiment directory: " + text.error()};
  v1::ExperimentManifest m;
  if (auto p = io::parse_json(*text, m); !p) return Error{dir + "/experiment.json: " + p.error()};
  return m;
}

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
  spec.views = std::max(1, m.views());
  spec.refine_poses = m.refine_poses();
  spec.physics.engine = m.engine();
  spec.certify.other_engines =
      std::vector<std::string>(m.certify_engines().begin(), m.certify_engines().end());
  spec.certify.drop_engine = m.drop_engine().empty() ? m.engine() : m.drop_engine();
  spec.certify.other_creep = m.has_certify_creep() ? m.certify_creep() : 0.0;
  spec.depth_noise = m.depth_noise();
  spec.uncertainty_pixels =
      m.has_uncertainty_pixels() ? m.uncertainty_pixels() : kDefaultUncertaintyPixels;
  if (!m.task().empty()) {
    spec.task = task_from_string(m.task()).value();
    for (const std::string& label : m.planners())
      spec.planners.push_back(planner_choice_from_string(label).value());
    spec.max_steps = m.max_steps();
    spec.hands = m.hands() == 0 ? 1 : m.hands();
  }
  return spec;
}

std::string experiment_difference(const v1::ExperimentManifest& a,
                                  const v1::ExperimentManifest& b) {
  std::string report;
  google::protobuf::util::MessageDifferencer differ;
  differ.ReportDifferencesToString(&report);
  differ.IgnoreField(v1::ExperimentManifest::descriptor()->FindFieldByName("shard"));
  if (differ.Compare(a, b)) return "";
  // The reporter's first line, e.g. "modified: seed: 5 -> 6" or "added: views: 2".
  const std::string first = report.substr(0, report.find('\n'));
  const size_t colon = first.find(": ");
  return colon == std::string::npos ? first : first.substr(colon + 2);
}

std::string run_caption(const ExperimentSpec& spec) {
  return std::to_string(spec.piles) + " piles of " + std::to_string(spec.min_objects) + "-" +
         std::to_string(spec.max_objects) + " boxes, seed " + std::to_string(spec.seed) + ", " +
         spec.physics.engine + "; " + version_line();
}

Result<std::vector<ResultRow>> read_rows(const std::string& path) {
  const auto text = read_text_file(path);
  if (!text) return Error{text.error()};
  auto rows = rows_from_csv(*text);
  if (!rows) return Error{path + ": " + rows.error()};
  return rows;
}

Result<bool> check_rows(const std::string& path, const ExperimentSpec& spec) {
  if (!spec.task) {
    auto rows = read_rows(path);
    return rows ? Result<bool>(true) : Result<bool>(Error{rows.error()});
  }
  const auto text = read_text_file(path);
  if (!text) return Error{text.error()};
  auto rows = task_rows_from_csv(*text);
  if (!rows) return Error{path + ": " + rows.error()};
  return true;
}

Result<bool> write_report(const std::string& dir, const std::vector<int>& piles,
                          const ExperimentSpec& spec) {
  std::string all;
  for (int k : piles) {
    const auto text = read_text_file(rows_path(dir, k));
    if (!text) return Error{text.error()};
    all += *text;
  }
  // Shards may run where gnuplot is not installed (the slim container); `merge` draws them later.
  if (spec.task) {
    auto rows = task_rows_from_csv(all);
    if (!rows) return Error{dir + "/rows: " + rows.error()};
    if (auto w = write_atomically(dir + "/steps.csv", task_rows_to_csv(*rows)); !w) return w;
    if (auto w = write_atomically(dir + "/tasks.md", tasks_markdown(*rows, spec)); !w) return w;
    if (auto p = write_task_plots(dir, *rows, spec); !p) spdlog::warn("no plots: {}", p.error());
    return true;
  }
  auto rows = rows_from_csv(all);
  if (!rows) return Error{dir + "/rows: " + rows.error()};
  if (auto w = write_atomically(dir + "/results.csv", rows_to_csv(*rows)); !w) return w;
  if (auto w = write_atomically(dir + "/table1.md", table1_markdown(*rows, spec)); !w) return w;
  if (auto p = write_plots(dir, *rows, spec); !p) spdlog::warn("no plots: {}", p.error());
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
    std::string differs = experiment_difference(*existing, manifest);
    if (differs.empty() && existing->shard() != manifest.shard())
      differs =
          "shard: " + std::to_string(existing->shard()) + " -> " + std::to_string(manifest.shard());
    if (!differs.empty())
      return Error{dir + " holds a different experiment (its experiment.json -> this run: " +
                   differs + "); use another --out"};
    return true;
  }
  return write_atomically(dir + "/experiment.json", io::to_json(manifest));
}

}  // namespace adom::experiment_dir
