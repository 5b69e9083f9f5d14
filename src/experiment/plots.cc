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
#include "experiment/experiment_dir.h"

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

constexpr int kBins = kBinsPerDecade * kDecades + 1;
using BinCounts = std::map<std::string, std::vector<long>>;  // per selector, per bin

BinCounts fig7_counts(const std::vector<ResultRow>& rows, const ExperimentSpec& spec,
                      Knowledge mode) {
  BinCounts counts;
  for (const SelectorChoice& s : spec.selectors) counts[s.name].assign(kBins + 1, 0);
  for (const ResultRow& r : rows) {
    if (!r.object || r.knowledge != mode || !counts.count(r.selector)) continue;
    const double bins = std::floor(std::log10(std::max(r.dU, kLowest) / kLowest) * kBinsPerDecade);
    counts[r.selector][static_cast<size_t>(std::min<double>(bins, kBins - 1))]++;
  }
  return counts;
}

// The x range Fig. 7 shows: from the lowest to the highest bin any selector filled.
std::pair<double, double> fig7_range(const BinCounts& counts) {
  int lo = kBins, hi = 0;
  for (const auto& [name, bins] : counts)
    for (int b = 0; b < kBins; ++b)
      if (bins[static_cast<size_t>(b)] > 0) lo = std::min(lo, b), hi = std::max(hi, b);
  if (lo > hi) lo = 0, hi = kBins - 1;
  return {bin_edge(lo), bin_edge(hi + 1)};
}

std::string fig7_data(const BinCounts& counts, const ExperimentSpec& spec, Knowledge mode) {
  std::string out = "dU_bin_J";
  for (const SelectorChoice& s : spec.selectors) out += "\t\"" + series_name(s.name, mode) + "\"";
  out += "\n";
  for (int b = 0; b <= kBins; ++b) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", bin_edge(b));
    out += buf;
    for (const SelectorChoice& s : spec.selectors)
      out += "\t" + std::to_string(counts.at(s.name)[static_cast<size_t>(b)]);
    out += "\n";
  }
  return out;
}

// One colour per selector (its place in the experiment) in every figure, one dash pattern per
// knowledge mode: solid full, dashed partial, dotted perceived.
constexpr const char* kColours[] = {"#1b9e77", "#d95f02", "#7570b3",
                                    "#e7298a", "#66a61e", "#a6761d"};

std::string series_style(size_t selector, Knowledge k) {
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

// Fig. 7, one knowledge mode: each selector's histogram as solid steps in its colour, and a
// marker of its own at the centre of every bin it filled (the legend shows the markers), so
// that overlapping histograms stay apart.
std::string fig7_plot(const std::string& file, const std::vector<size_t>& selectors) {
  static constexpr int kMarkers[] = {7, 5, 9, 11, 13, 15};  // disc, square, triangles, diamond...
  const double centre = std::pow(10.0, 0.5 / kBinsPerDecade);  // a log bin's middle
  std::string s = "plot";
  for (size_t i = 0; i < selectors.size(); ++i) {
    const std::string col = std::to_string(i + 2);
    const std::string colour =
        std::string("lc rgb '") + kColours[selectors[i] % std::size(kColours)] + "'";
    char x[32];
    std::snprintf(x, sizeof x, "($1*%.6g)", centre);
    s += std::string(i ? ", ''" : " '" + file + "'") + " using 1:(column(" + col +
         ") > 0 ? column(" + col + ") : 0.5) notitle with steps lw 2 " + colour + " dt 1, ''" +
         " using " + x + ":(column(" + col + ") > 0 ? column(" + col +
         ") : 1/0) title columnhead(" + col + ") with points pt " +
         std::to_string(kMarkers[selectors[i] % std::size(kMarkers)]) + " ps 1.3 " + colour;
  }
  return s + "\n";
}

std::string script(const ExperimentSpec& spec, double fig6_floor,
                   const std::map<Knowledge, std::pair<double, double>>& fig7_ranges) {
  std::vector<std::pair<size_t, Knowledge>> fig6_series;
  for (size_t s = 0; s < spec.selectors.size(); ++s)
    for (Knowledge k : spec.knowledge) fig6_series.emplace_back(s, k);
  std::string s =
      "set datafile separator '\\t'\nset key autotitle columnhead outside right\nset grid\n";
  for (const char* format : {"png", "svg"}) {
    const std::string term =
        std::string(format) == "png" ? "pngcairo size 900,600" : "svg size 900,600";
    s += "set terminal " + term + "\nset output 'fig6." + format + "'\n";
    s += "set title \"Fig. 6: mean individual dU against the number of piles\\n" +
         experiment_dir::run_caption(spec) + "\"\n";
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
      std::vector<size_t> fig7_series;
      for (size_t i = 0; i < spec.selectors.size(); ++i) fig7_series.push_back(i);
      const std::string name = to_string(k);
      s += "set output 'fig7-" + name + "." + format + "'\n";
      s += "set title \"Fig. 7: individual dU after one removal, " + name + " knowledge\\n" +
           experiment_dir::run_caption(spec) + "\"\n";
      char xlabel[96];  // the first bin's top edge, from the binning itself
      std::snprintf(xlabel, sizeof xlabel,
                    "set xlabel 'dU (J), log bins (first bin: dU < %.3g J)'\n", bin_edge(1));
      s += std::string(xlabel) + "set ylabel 'boxes'\n";
      // Empty bins sit on the axis's bottom (0.5 on a log axis), so a bin of 1 stands above it.
      char xrange[64];  // the bins filled, not the binning's ten decades
      std::snprintf(xrange, sizeof xrange, "set xrange [%g:%g]\n", fig7_ranges.at(k).first,
                    fig7_ranges.at(k).second);
      s += "set logscale xy\nset yrange [0.5:*]\nset format x '10^{%L}'\nset format y '%g'\n" +
           std::string(xrange);
      s += fig7_plot("fig7-" + name + ".dat", fig7_series);
      s += "set xrange [*:*]\n";
    }
  }
  return s;
}

}  // namespace

Result<bool> write_plots(const std::string& dir, const std::vector<ResultRow>& rows,
                         const ExperimentSpec& spec) {
  double fig6_floor = 0;
  if (auto w = write_text_file(dir + "/fig6.dat", fig6_data(rows, spec, fig6_floor)); !w) return w;
  std::map<Knowledge, std::pair<double, double>> fig7_ranges;
  for (Knowledge k : spec.knowledge) {
    const BinCounts counts = fig7_counts(rows, spec, k);
    fig7_ranges[k] = fig7_range(counts);
    if (auto w =
            write_text_file(dir + "/fig7-" + to_string(k) + ".dat", fig7_data(counts, spec, k));
        !w)
      return w;
  }
  if (auto w = write_text_file(dir + "/plots.gp", script(spec, fig6_floor, fig7_ranges)); !w)
    return w;
  const std::string command = "cd '" + dir + "' && gnuplot plots.gp 2> gnuplot.log";
  if (std::system(command.c_str()) != 0)
    return Error{"gnuplot failed drawing the plots (see " + dir +
                 "/gnuplot.log; Debian package gnuplot-nox)"};
  std::remove((dir + "/gnuplot.log").c_str());
  return true;
}

}  // namespace adom
