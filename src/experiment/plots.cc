// SPDX-License-Identifier: Apache-2.0
// Fig. 6 and Fig. 7 as PNG and SVG. The numbers go to plain data files (fig6.dat, fig7-*.dat)
// and gnuplot only draws them, so the figures can be redrawn or restyled from the data alone.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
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
// that did not move) are counted in the first bin. Each row is a bin's lower edge; a last row at
// the top edge closes the last bin, so that gnuplot's `steps` draws every bin as a flat top.
constexpr double kLowest = 1e-6;
constexpr int kBinsPerDecade = 4, kDecades = 10;

double bin_edge(int b) { return kLowest * std::pow(10.0, static_cast<double>(b) / kBinsPerDecade); }

std::string fig7_data(const std::vector<ResultRow>& rows, const ExperimentSpec& spec,
                      Knowledge mode) {
  constexpr int kBins = kBinsPerDecade * kDecades + 1;
  std::map<std::string, std::vector<long>> counts;
  for (const SelectorChoice& s : spec.selectors) counts[s.name].assign(kBins + 1, 0);
  for (const ResultRow& r : rows) {
    if (!r.object || r.knowledge != mode || !counts.count(r.selector)) continue;
    const double bins = std::floor(std::log10(std::max(r.dU, kLowest) / kLowest) * kBinsPerDecade);
    counts[r.selector][static_cast<size_t>(std::min<double>(bins, kBins - 1))]++;
  }
  std::string out = "dU_bin_J";
  for (const SelectorChoice& s : spec.selectors) out += "\t\"" + series_name(s.name, mode) + "\"";
  out += "\n";
  for (int b = 0; b <= kBins; ++b) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", bin_edge(b));
    out += buf;
    for (const SelectorChoice& s : spec.selectors) out += "\t" + std::to_string(counts[s.name][b]);
    out += "\n";
  }
  return out;
}

// One colour per selector (its place in the experiment) in every figure, one dash pattern per
// knowledge mode: solid full, dashed partial, dotted perceived.
std::string series_style(size_t selector, Knowledge k) {
  static constexpr const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3",
                                             "#e7298a", "#66a61e", "#a6761d"};
  const int dash = k == Knowledge::kFull ? 1 : k == Knowledge::kPartial ? 2 : 3;
  return std::string("lw 2 lc rgb '") + kColours[selector % std::size(kColours)] + "' dt " +
         std::to_string(dash);
}

// "plot 'file' using 1:(y of column 2) ... , '' using 1:(y of column 3) ..." with each series'
// title from its column head and its style.
std::string plot_command(const std::string& file, const std::string& y_of_column,
                         const std::string& with,
                         const std::vector<std::pair<size_t, Knowledge>>& series) {
  std::string s = "plot";
  for (size_t i = 0; i < series.size(); ++i) {
    std::string y = y_of_column;
    for (size_t at; (at = y.find('#')) != std::string::npos;)
      y.replace(at, 1, std::to_string(i + 2));
    s += std::string(i ? ", ''" : " '" + file + "'") + " using 1:" + y + " title columnhead(" +
         std::to_string(i + 2) + ") with " + with + " " +
         series_style(series[i].first, series[i].second);
  }
  return s + "\n";
}

std::string script(const ExperimentSpec& spec, double fig6_floor) {
  std::vector<std::pair<size_t, Knowledge>> fig6_series;
  for (size_t s = 0; s < spec.selectors.size(); ++s)
    for (Knowledge k : spec.knowledge) fig6_series.emplace_back(s, k);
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
      s += plot_command("fig6.dat", "(column(#) > 0 ? column(#) : 1/0)", "lines", fig6_series);
    } else {  // nothing moved on any pile: a flat line at 0, not a log axis with no points
      s += "set format y '%g'\nset yrange [*:*]\n";
      s += plot_command("fig6.dat", "#", "lines", fig6_series);
    }
    for (Knowledge k : spec.knowledge) {
      std::vector<std::pair<size_t, Knowledge>> fig7_series;
      for (size_t i = 0; i < spec.selectors.size(); ++i) fig7_series.emplace_back(i, k);
      const std::string name = to_string(k);
      s += "set output 'fig7-" + name + "." + format + "'\n";
      s += "set title 'Fig. 7: individual dU after one removal, " + name + " knowledge'\n";
      char xlabel[96];  // the first bin's top edge, from the binning itself
      std::snprintf(xlabel, sizeof xlabel,
                    "set xlabel 'dU (J), log bins (first bin: dU < %.3g J)'\n", bin_edge(1));
      s += std::string(xlabel) + "set ylabel 'boxes'\n";
      // Empty bins sit on the axis's bottom (0.5 on a log axis), so a bin of 1 stands above it.
      s += "set logscale xy\nset yrange [0.5:*]\nset format x '10^{%L}'\nset format y '%g'\n";
      s += plot_command("fig7-" + name + ".dat", "(column(#) > 0 ? column(#) : 0.5)", "steps",
                        fig7_series);
    }
  }
  return s;
}

}  // namespace

Result<bool> write_plots(const std::string& dir, const std::vector<ResultRow>& rows,
                         const ExperimentSpec& spec) {
  double fig6_floor = 0;
  if (auto w = write_text_file(dir + "/fig6.dat", fig6_data(rows, spec, fig6_floor)); !w) return w;
  for (Knowledge k : spec.knowledge)
    if (auto w = write_text_file(dir + "/fig7-" + to_string(k) + ".dat", fig7_data(rows, spec, k));
        !w)
      return w;
  if (auto w = write_text_file(dir + "/plots.gp", script(spec, fig6_floor)); !w) return w;
  const std::string command = "cd '" + dir + "' && gnuplot plots.gp 2> gnuplot.log";
  if (std::system(command.c_str()) != 0)
    return Error{"gnuplot failed drawing the plots (see " + dir +
                 "/gnuplot.log; Debian package gnuplot-nox)"};
  std::remove((dir + "/gnuplot.log").c_str());
  return true;
}

}  // namespace adom
