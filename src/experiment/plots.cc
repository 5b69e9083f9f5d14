// SPDX-License-Identifier: Apache-2.0
// Fig. 6 and Fig. 7 as PNG and SVG. The numbers go to plain data files (fig6.dat, fig7-*.dat)
// and gnuplot only draws them, so the figures can be redrawn or restyled from the data alone.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include "adom/experiment.h"
#include "adom/scene_io.h"

namespace adom {
namespace {

std::string series_name(const std::string& selector, Knowledge k) {
  std::string s = selector;
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s + " " + to_string(k);
}

// Running mean of individual dU over piles 1..n, one column per selector-mode. `floor` becomes
// the decade below the smallest positive mean once a tenth of the piles are in (the first piles'
// means can be ~1e-15 J, nothing moved, and would squash the curves); 0 when no mean is positive.
std::string fig6_data(const std::vector<ResultRow>& rows, const ExperimentSpec& spec,
                      double& floor) {
  std::map<int, std::map<std::pair<std::string, Knowledge>, std::pair<double, double>>> per_pile;
  for (const ResultRow& r : rows)
    if (r.object) {
      auto& acc = per_pile[r.pile][{r.selector, r.knowledge}];
      acc.first += r.dU, acc.second += 1;
    }
  std::string out = "piles";
  for (const SelectorChoice& s : spec.selectors)
    for (Knowledge k : spec.knowledge) out += "\t\"" + series_name(s.name, k) + "\"";
  out += "\n";
  std::map<std::pair<std::string, Knowledge>, std::pair<double, double>> total;
  int n = 0;
  double smallest = INFINITY;
  const int settled_from = std::max<int>(1, static_cast<int>(per_pile.size()) / 10);
  for (const auto& [pile, sums] : per_pile) {
    out += std::to_string(++n);
    for (const auto& [key, acc] : sums)
      total[key].first += acc.first, total[key].second += acc.second;
    for (const SelectorChoice& s : spec.selectors)
      for (Knowledge k : spec.knowledge) {
        const auto& t = total[{s.name, k}];
        const double mean = t.second > 0 ? t.first / t.second : 0.0;
        if (n >= settled_from && mean > 0) smallest = std::min(smallest, mean);
        char buf[40];
        std::snprintf(buf, sizeof buf, "\t%.6g", mean);
        out += buf;
      }
    out += "\n";
  }
  floor = std::isfinite(smallest) ? std::pow(10.0, std::floor(std::log10(smallest))) : 0.0;
  return out;
}

// Counts of individual dU in log-spaced bins, 4 per decade from 1e-6 J; smaller values (boxes
// that did not move) are counted at 1e-6.
constexpr double kLowest = 1e-6;
constexpr int kBinsPerDecade = 4, kDecades = 10;

std::string fig7_data(const std::vector<ResultRow>& rows, const ExperimentSpec& spec,
                      Knowledge mode) {
  std::map<std::string, std::vector<long>> counts;
  for (const SelectorChoice& s : spec.selectors)
    counts[s.name].assign(kBinsPerDecade * kDecades + 1, 0);
  for (const ResultRow& r : rows) {
    if (!r.object || r.knowledge != mode || !counts.count(r.selector)) continue;
    const double bins = std::floor(std::log10(std::max(r.dU, kLowest) / kLowest) * kBinsPerDecade);
    counts[r.selector][static_cast<size_t>(std::min<double>(bins, kBinsPerDecade * kDecades))]++;
  }
  std::string out = "dU_bin_J";
  for (const SelectorChoice& s : spec.selectors) out += "\t\"" + series_name(s.name, mode) + "\"";
  out += "\n";
  for (int b = 0; b <= kBinsPerDecade * kDecades; ++b) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g",
                  kLowest * std::pow(10.0, static_cast<double>(b) / kBinsPerDecade));
    out += buf;
    for (const SelectorChoice& s : spec.selectors) out += "\t" + std::to_string(counts[s.name][b]);
    out += "\n";
  }
  return out;
}

std::string script(int fig6_series, int fig7_series, const std::vector<Knowledge>& modes,
                   double fig6_floor) {
  std::string s =
      "set datafile separator '\\t'\nset key autotitle columnhead outside right\nset grid\n";
  for (const char* format : {"png", "svg"}) {
    const std::string term =
        std::string(format) == "png" ? "pngcairo size 900,600" : "svg size 900,600";
    s += "set terminal " + term + "\nset output 'fig6." + format + "'\n";
    s += "set title 'Fig. 6: mean individual dU against the number of piles'\n";
    s += "set xlabel 'piles'\nset ylabel 'mean dU (J)'\nunset logscale\nset format x '%g'\n";
    if (fig6_floor > 0) {
      char range[64];
      std::snprintf(range, sizeof range, "set yrange [%g:*]\n", fig6_floor);
      s += "set format y '10^{%L}'\nset logscale y\n" + std::string(range);
      s += "plot for [i=2:" + std::to_string(fig6_series + 1) +
           "] 'fig6.dat' using 1:(column(i) > 0 ? column(i) : 1/0) with lines lw 2\n";
    } else {  // nothing moved on any pile: a flat line at 0, not a log axis with no points
      s += "set format y '%g'\nset yrange [*:*]\n";
      s += "plot for [i=2:" + std::to_string(fig6_series + 1) +
           "] 'fig6.dat' using 1:i with lines lw 2\n";
    }
    s += "set autoscale y\n";
    for (Knowledge k : modes) {
      const std::string name = to_string(k);
      s += "set output 'fig7-" + name + "." + format + "'\n";
      s += "set title 'Fig. 7: individual dU after one removal, " + name + " knowledge'\n";
      s += "set xlabel 'dU (J), log bins (first bin: dU <= 1e-6 J)'\nset ylabel 'boxes'\n";
      s += "set logscale xy\nset autoscale y\nset format x '10^{%L}'\nset format y '%g'\n";
      s += "plot for [i=2:" + std::to_string(fig7_series + 1) + "] 'fig7-" + name +
           ".dat' using 1:(column(i) > 0 ? column(i) : 1/0) with histeps lw 2\n";
    }
  }
  return s;
}

}  // namespace

Result<bool> write_plots(const std::string& dir, const std::vector<ResultRow>& rows,
                         const ExperimentSpec& spec) {
  const int series = static_cast<int>(spec.selectors.size() * spec.knowledge.size());
  double fig6_floor = 0;
  if (auto w = write_text_file(dir + "/fig6.dat", fig6_data(rows, spec, fig6_floor)); !w) return w;
  for (Knowledge k : spec.knowledge)
    if (auto w = write_text_file(dir + "/fig7-" + to_string(k) + ".dat", fig7_data(rows, spec, k));
        !w)
      return w;
  if (auto w = write_text_file(
          dir + "/plots.gp",
          script(series, static_cast<int>(spec.selectors.size()), spec.knowledge, fig6_floor));
      !w)
    return w;
  const std::string command = "cd '" + dir + "' && gnuplot plots.gp 2> gnuplot.log";
  if (std::system(command.c_str()) != 0)
    return Error{"gnuplot failed drawing the plots (see " + dir +
                 "/gnuplot.log; Debian package gnuplot-nox)"};
  std::remove((dir + "/gnuplot.log").c_str());
  return true;
}

}  // namespace adom
