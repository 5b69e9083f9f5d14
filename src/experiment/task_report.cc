// SPDX-License-Identifier: Apache-2.0
// tasks.md and the cumulative-dU figure of a clear or retrieve experiment (docs/planners.md).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "adom/experiment.h"
#include "adom/scene_io.h"
#include "experiment/experiment_dir.h"

namespace adom {
namespace {

// One task: one planner x mode on one pile.
struct Trial {
  int pile = 0;
  bool reached = false;  // cleared, or the target removed
  std::string stop_reason;
  int removals = 0, unsafe = 0, collapses = 0;
  double sum_dU = 0.0, sum_dS = 0.0, seconds = 0.0, max_seconds = 0.0;
  int removals_before_target = 0;
  std::optional<bool> collapse_free;  // at its first step
  std::vector<double> cumulative_dU;  // after each step
};

using Series = std::pair<std::string, Knowledge>;

std::map<Series, std::map<int, Trial>> trials_of(const std::vector<TaskRow>& rows) {
  std::map<Series, std::map<int, Trial>> out;
  for (const TaskRow& r : rows) {
    Trial& t = out[{r.planner, r.knowledge}][r.pile];
    t.pile = r.pile;
    if (r.end()) {
      t.reached = r.cleared || r.target_removed;
      t.stop_reason = r.stop_reason;
      continue;
    }
    if (r.step == 1) t.collapse_free = r.collapse_free;
    ++t.removals;
    t.unsafe += r.safe ? 0 : 1;
    t.collapses += r.max_dU > 1.0 ? 1 : 0;
    t.sum_dU += r.sum_dU;
    t.sum_dS += r.sum_dS;
    t.seconds += r.seconds;
    t.max_seconds = std::max(t.max_seconds, r.seconds);
    if (r.target && r.removed != r.target) ++t.removals_before_target;
    t.cumulative_dU.push_back(t.sum_dU);
  }
  return out;
}

std::string num(double v, const char* format = "%.3g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The planner x mode series in spec order (the oracle in its one mode).
std::vector<Series> series_of(const std::map<Series, std::map<int, Trial>>& trials,
                              const ExperimentSpec& spec) {
  std::vector<Series> out;
  for (const PlannerChoice& p : spec.planners)
    for (Knowledge k : spec.knowledge)
      if (trials.count({p.label(), k})) out.push_back({p.label(), k});
  return out;
}

const std::map<int, Trial>* oracle_of(const std::map<Series, std::map<int, Trial>>& trials,
                                      const ExperimentSpec& spec) {
  for (const PlannerChoice& p : spec.planners)
    if (p.name == "oracle")
      for (Knowledge k : spec.knowledge)
        if (auto it = trials.find({p.label(), k}); it != trials.end()) return &it->second;
  return nullptr;
}

}  // namespace

std::string tasks_markdown(const std::vector<TaskRow>& rows, const ExperimentSpec& spec) {
  const auto trials = trials_of(rows);
  const bool retrieve = spec.task == Task::kRetrieve;
  const std::map<int, Trial>* oracle = oracle_of(trials, spec);
  std::string md = std::string("# ") + (retrieve ? "Retrieval" : "Clearing") + ": " +
                   std::to_string(spec.piles) + " piles, seed " + std::to_string(spec.seed) +
                   ", engine " + spec.physics.engine + "\n\n";
  md +=
      "A collapse is a step that moves another box by more than 1 J. Summed dU and dS are over "
      "every step of a task; \"unsafe\" counts the steps where the planner judged no option "
      "safe and took the least bad; \"ended early\" the tasks that stopped before their goal. "
      "Planning time is per step.\n\n";
  md += std::string("| planner | knowledge | piles | ") + (retrieve ? "target freed" : "cleared") +
        " | piles with a collapse | collapses | median sum dU (J) | mean sum dU (J) | mean sum dS "
        "(m) | " +
        (retrieve ? "mean removals before the target" : "mean removals") +
        " | unsafe steps | ended early | plan s/step mean | max |";
  if (oracle) md += " collapsed where the oracle did not | sum dU / oracle's |";
  md += "\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|";
  if (oracle) md += "---|---|";
  md += "\n";
  for (const Series& s : series_of(trials, spec)) {
    const auto& per_pile = trials.at(s);
    int reached = 0, collapsed = 0, collapses = 0, unsafe = 0, early = 0, removals = 0, steps = 0;
    int mistakes = 0;
    double sum_dS = 0.0, seconds = 0.0, max_seconds = 0.0, total = 0.0, oracle_total = 0.0;
    std::vector<double> sums;
    for (const auto& [pile, t] : per_pile) {
      reached += t.reached;
      collapsed += t.collapses > 0;
      collapses += t.collapses;
      unsafe += t.unsafe;
      early += !t.reached;
      removals += retrieve ? t.removals_before_target : t.removals;
      steps += t.removals;
      sum_dS += t.sum_dS;
      seconds += t.seconds;
      max_seconds = std::max(max_seconds, t.max_seconds);
      sums.push_back(t.sum_dU);
      total += t.sum_dU;
      if (oracle)
        if (auto o = oracle->find(pile); o != oracle->end()) {
          mistakes += t.collapses > 0 && o->second.collapses == 0;
          oracle_total += o->second.sum_dU;
        }
    }
    const double n = static_cast<double>(per_pile.size());
    md += "| " + s.first + " | " + to_string(s.second) + " | " + std::to_string(per_pile.size()) +
          " | " + std::to_string(reached) + " | " + std::to_string(collapsed) + " | " +
          std::to_string(collapses) + " | " + num(median(sums)) + " | " + num(total / n) + " | " +
          num(sum_dS / n) + " | " + num(removals / n) + " | " + std::to_string(unsafe) + " | " +
          std::to_string(early) + " | " + num(steps ? seconds / steps : 0.0) + " | " +
          num(max_seconds) + " |";
    if (oracle)
      md += " " + std::to_string(mistakes) + " | " +
            (oracle_total > 0 ? num(total / oracle_total) : std::string("-")) + " |";
    md += "\n";
  }
  if (oracle) {
    int yes = 0, no = 0, undecided = 0;
    for (const auto& [pile, t] : *oracle) {
      if (!t.collapse_free)
        ++undecided;
      else
        (*t.collapse_free ? yes : no)++;
    }
    md += "\nThe oracle (reads the truth) at each pile's first step: an order without a collapse " +
          std::string("exists in ") + std::to_string(yes) + " piles, none exists in " +
          std::to_string(no) + ", not decided within its time in " + std::to_string(undecided) +
          ".\n";
  }
  return md;
}

Result<bool> write_task_plots(const std::string& dir, const std::vector<TaskRow>& rows,
                              const ExperimentSpec& spec) {
  const auto trials = trials_of(rows);
  const std::vector<Series> series = series_of(trials, spec);
  // Mean over piles of the summed dU after each step; a task that ended keeps its total.
  size_t longest = 0;
  for (const Series& s : series)
    for (const auto& [pile, t] : trials.at(s)) longest = std::max(longest, t.cumulative_dU.size());
  std::string data = "step";
  for (const Series& s : series) data += "\t\"" + s.first + " " + to_string(s.second) + "\"";
  data += "\n";
  for (size_t step = 0; step <= longest; ++step) {
    data += std::to_string(step);
    for (const Series& s : series) {
      double sum = 0.0;
      for (const auto& [pile, t] : trials.at(s))
        if (step > 0 && !t.cumulative_dU.empty())
          sum += t.cumulative_dU[std::min(step, t.cumulative_dU.size()) - 1];
      data += "\t" + num(sum / std::max<size_t>(1, trials.at(s).size()), "%.6g");
    }
    data += "\n";
  }
  if (auto w = write_text_file(dir + "/cumulative-dU.dat", data); !w) return w;
  std::string gp = "set datafile separator '\\t'\nset key outside right\nset grid\n";
  for (const char* format : {"png", "svg"}) {
    gp += std::string("set terminal ") +
          (std::string(format) == "png" ? "pngcairo size 900,600" : "svg size 900,600") +
          "\nset output 'cumulative-dU." + format + "'\n";
    gp += "set title \"" + std::string(spec.task == Task::kRetrieve ? "Retrieval" : "Clearing") +
          ": mean summed dU against the step\\n" + experiment_dir::run_caption(spec) + "\"\n";
    gp += "set xlabel 'removals'\nset ylabel 'mean summed dU (J)'\nplot";
    for (size_t i = 0; i < series.size(); ++i)
      gp += std::string(i ? "," : "") + " 'cumulative-dU.dat' using 1:" + std::to_string(i + 2) +
            " title columnhead(" + std::to_string(i + 2) + ") with lines lw 2";
    gp += "\n";
  }
  if (auto w = write_text_file(dir + "/tasks.gp", gp); !w) return w;
  const std::string command = "cd '" + dir + "' && gnuplot tasks.gp 2> gnuplot.log";
  if (std::system(command.c_str()) != 0)
    return Error{"gnuplot failed drawing the task figure (see " + dir +
                 "/gnuplot.log; Debian package gnuplot-nox)"};
  std::remove((dir + "/gnuplot.log").c_str());
  return true;
}

}  // namespace adom
