// SPDX-License-Identifier: Apache-2.0
// results.csv: one row per pile x selector x mode x remaining box. Numbers are written in their
// shortest round-trip form, so a merge that reads them back reproduces them bit for bit.

#include "adom/experiment.h"
#include "experiment/csv_fields.h"

namespace adom {
namespace {

using csv::parse;
using csv::split;
using csv::text_of;

constexpr const char* kHeader =
    "pile,seed,objects,selector,knowledge,selected,refused,seconds,rest,object,dU,dS,views";
// Files written before the views column had 12 fields; their rows read as one view.
constexpr size_t kFields = 13, kFieldsWithoutViews = 12;

Result<ResultRow> row_from(const std::vector<std::string_view>& f) {
  ResultRow r;
  const auto knowledge = knowledge_from_string(std::string(f[4]));
  int refused = 0, rest = 0;
  bool ok = parse(f[0], r.pile) && parse(f[1], r.seed) && parse(f[2], r.objects) && !f[3].empty() &&
            knowledge && parse(f[6], refused) && parse(f[7], r.seconds) && parse(f[8], rest);
  if (!ok) return Error{"malformed fields"};
  r.selector = std::string(f[3]);
  r.knowledge = *knowledge;
  if (refused != (f[5].empty() ? 1 : 0)) return Error{"'refused' disagrees with 'selected'"};
  if (!f[5].empty()) {
    int selected = 0, object = 0;
    if (!parse(f[5], selected) || !parse(f[9], object) || !parse(f[10], r.dU) ||
        !parse(f[11], r.dS))
      return Error{"malformed selected/object/dU/dS"};
    r.selected = selected;
    r.object = object;
  }
  r.rest = rest != 0;
  if (f.size() == kFields && (!parse(f[12], r.views) || r.views < 1))
    return Error{"malformed views"};
  return r;
}

}  // namespace

std::string rows_to_csv(const std::vector<ResultRow>& rows, bool header) {
  std::string out = header ? std::string(kHeader) + "\n" : "";
  for (const ResultRow& r : rows) {
    out += text_of(r.pile) + "," + text_of(r.seed) + "," + text_of(r.objects) + "," + r.selector +
           "," + to_string(r.knowledge) + "," + (r.selected ? text_of(*r.selected) : "") + "," +
           (r.refused() ? "1" : "0") + "," + text_of(r.seconds) + "," + (r.rest ? "1" : "0") + ",";
    if (r.object)
      out += text_of(*r.object) + "," + text_of(r.dU) + "," + text_of(r.dS);
    else
      out += ",,";
    out += "," + text_of(r.views) + "\n";
  }
  return out;
}

Result<std::vector<ResultRow>> rows_from_csv(std::string_view csv) {
  // Files written before the views column read as one view each.
  return csv::read_lines<ResultRow>(csv, "results", {kFieldsWithoutViews, kFields}, row_from);
}

}  // namespace adom
