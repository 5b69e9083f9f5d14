// SPDX-License-Identifier: Apache-2.0
// table1.md: the paper's Table I recomputed from the result rows, then the paper's figures.
// Means and standard deviations (sample, n - 1) of dU and dS are over individual remaining boxes,
// as the paper's sums (~14 boxes x 500 piles) imply; runtimes are over selections.

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "adom/experiment.h"

namespace adom {
namespace {

struct Stats {
  double n = 0, sum = 0, sum_sq = 0;
  void add(double x) { n += 1, sum += x, sum_sq += x * x; }
  double mean() const { return n > 0 ? sum / n : NAN; }
  double std_dev() const {
    return n > 1 ? std::sqrt(std::max(0.0, (sum_sq - sum * sum / n) / (n - 1))) : NAN;
  }
};

// A pile is disturbed when its removal moved some remaining box by more than this (J).
constexpr double kDisturbed = 1.0;

struct Column {
  Stats seconds, dU, dS, views;
  int piles = 0, refused = 0, unsettled = 0;
  std::set<int> disturbed;  // piles with a box moved by more than kDisturbed
};

std::string uncertainty_text(double pixels) {
  if (pixels == 0.0) return std::string("off (poses taken as exact)");
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g pixels", pixels);
  return buf;
}

std::string num(double x) {
  if (std::isnan(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", x);
  return buf;
}

// Means below this (J for dU, m for dS) are integration noise: a percentage of them means nothing.
constexpr double kResolution = 1e-6;

std::string percent(double full, double partial) {
  if (!(full >= kResolution) || std::isnan(partial)) return "N/A";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * (partial - full) / full);
  return buf;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Table I of Ornan & Degani (IROS 2013), columns CHA full/partial, DBA full/partial, KBA
// full/partial.
constexpr const char* kPaperTable =
    R"(| | CHA full | CHA partial | DBA full | DBA partial | KBA full | KBA partial |
|---|---|---|---|---|---|---|
| Mean runtime (s) | 5.5e-5 | 3.3e-4 | 9.8e1 | 3.3e1 | 2.5e-2 | 1.6e-2 |
| Std. dev. | 1.4e-4 | 2.3e-4 | 1.0e2 | 1.6e1 | 1.3e-2 | 9.4e-3 |
| Mean dU (J) | 2.7e0 | 3.6e0 | 2.5e-1 | 2.4e0 | 4.9e-1 | 5.8e-1 |
| Std. dev. | 19 | 26 | 5.5 | 18 | 7.3 | 6.7 |
| % increase | N/A | 31.9% | N/A | 880% | N/A | 16.6% |
| Sum dU (J) | 1.9e4 | 2.6e4 | 1.7e3 | 1.7e4 | 3.5e3 | 4.1e3 |
| Mean dS (m) | 6.5e-3 | 8.4e-3 | 7.2e-4 | 5.8e-3 | 1.4e-3 | 1.6e-3 |
| Std. dev. | 3.4e-2 | 4.5e-2 | 1.2e-2 | 3.6e-2 | 1.6e-2 | 1.6e-2 |
| % increase | N/A | 27.8% | N/A | 701% | N/A | 12.0% |
| Sum dS (m) | 46 | 59 | 5.1 | 41 | 9.8 | 11.0 |
)";

}  // namespace

std::string table1_markdown(const std::vector<ResultRow>& rows, const ExperimentSpec& spec) {
  using Key = std::pair<std::string, Knowledge>;
  std::map<Key, Column> columns;
  std::set<std::tuple<int, std::string, Knowledge>>
      seen;  // one selection per pile x selector x mode
  std::set<int> piles;
  for (const ResultRow& r : rows) {
    Column& c = columns[{r.selector, r.knowledge}];
    piles.insert(r.pile);
    if (seen.insert({r.pile, r.selector, r.knowledge}).second) {
      c.seconds.add(r.seconds);
      c.views.add(r.views);
      ++c.piles;
      c.refused += r.refused();
      c.unsettled += !r.refused() && !r.rest;
    }
    if (r.object) c.dU.add(r.dU), c.dS.add(r.dS);
    if (r.object && r.dU > kDisturbed) c.disturbed.insert(r.pile);
  }

  std::vector<Key> keys;
  std::string head = "| |", rule = "|---|";
  for (const SelectorChoice& s : spec.selectors)
    for (Knowledge k : spec.knowledge) {
      keys.push_back({s.name, k});
      head += " " + upper(s.name) + " " + to_string(k) + " |";
      rule += "---|";
    }
  auto line = [&](const std::string& label, auto cell) {
    std::string out = "| " + label + " |";
    for (const Key& k : keys) out += " " + cell(k, columns[k]) + " |";
    return out + "\n";
  };
  auto increase = [&](auto stat) {
    return [&, stat](const Key& k, const Column& c) {
      if (k.second == Knowledge::kFull) return std::string("N/A");
      const auto full = columns.find({k.first, Knowledge::kFull});
      return full == columns.end() ? std::string("N/A")
                                   : percent(stat(full->second).mean(), stat(c).mean());
    };
  };
  const auto seconds = [](const Column& c) { return c.seconds; };
  const auto du = [](const Column& c) { return c.dU; };
  const auto ds = [](const Column& c) { return c.dS; };

  std::string out = "# Table I, recomputed\n\n";
  out += std::to_string(piles.size()) + " piles, seed " + std::to_string(spec.seed) + ", " +
         std::to_string(spec.min_objects) + "-" + std::to_string(spec.max_objects) +
         " boxes each. dU and dS statistics are over individual remaining boxes; runtimes over "
         "selections" +
         (spec.timing ? "" : " (not recorded: --no-timing)") + ". Partial knowledge: " +
         (spec.hidden_contacts_known ? "observed boxes' contacts with hidden boxes are known"
                                     : "contacts with hidden boxes are unknown") +
         (spec.views > 1 ? "; up to " + std::to_string(spec.views) +
                               " views (a second look while the pick could carry unseen mass)"
                         : std::string()) +
         (spec.refine_poses ? "; perceived poses refined (pushed apart, lowered onto supports)"
                            : std::string()) +
         (spec.uncertainty_pixels != kDefaultUncertaintyPixels
              ? "; perceived pose uncertainty " + uncertainty_text(spec.uncertainty_pixels)
              : std::string()) +
         ". Physics: the " + spec.physics.engine +
         " engine (experiment.json lists every parameter). % increase is N/A where the "
         "full-knowledge mean is below 1e-6 (J or m: integration noise).\n\n";
  out += head + "\n" + rule + "\n";
  out +=
      line("Mean runtime (s)", [&](const Key&, const Column& c) { return num(seconds(c).mean()); });
  out += line("Std. dev.", [&](const Key&, const Column& c) { return num(seconds(c).std_dev()); });
  out += line("Mean dU (J)", [&](const Key&, const Column& c) { return num(du(c).mean()); });
  out += line("Std. dev.", [&](const Key&, const Column& c) { return num(du(c).std_dev()); });
  out += line("% increase", increase(du));
  out += line("Sum dU (J)", [&](const Key&, const Column& c) { return num(du(c).sum); });
  out += line("Mean dS (m)", [&](const Key&, const Column& c) { return num(ds(c).mean()); });
  out += line("Std. dev.", [&](const Key&, const Column& c) { return num(ds(c).std_dev()); });
  out += line("% increase", increase(ds));
  out += line("Sum dS (m)", [&](const Key&, const Column& c) { return num(ds(c).sum); });
  out += line("Piles", [&](const Key&, const Column& c) { return std::to_string(c.piles); });
  out += line("Piles with a box moved > 1 J",
              [&](const Key&, const Column& c) { return std::to_string(c.disturbed.size()); });
  if (spec.views > 1)
    out += line("Views per selection (mean)",
                [&](const Key&, const Column& c) { return num(c.views.mean()); });
  out += line("Refused (no safe option)",
              [&](const Key&, const Column& c) { return std::to_string(c.refused); });
  out += line("Not at rest after removal",
              [&](const Key&, const Column& c) { return std::to_string(c.unsettled); });
  out += "\n## The paper's Table I (500 piles, Gazebo)\n\n";
  out += kPaperTable;
  return out;
}

}  // namespace adom
