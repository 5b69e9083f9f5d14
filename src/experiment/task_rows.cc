// SPDX-License-Identifier: Apache-2.0
// steps.csv: one row per pile x planner x mode x step, and one end row per task. Numbers in their
// shortest round-trip form, as results.csv, so merges reproduce them bit for bit.

#include "adom/experiment.h"
#include "experiment/csv_fields.h"

namespace adom {
namespace {

using csv::parse;
using csv::split;
using csv::text_of;

constexpr const char* kHeader =
    "pile,seed,objects,planner,knowledge,target,step,removed,safe,collapse_free,seconds,states,"
    "views,max_dU,sum_dU,sum_dS,boxes_left,rest,cleared,target_removed,stop_reason,held";
// Files written before the second hand have no `held` column.
constexpr size_t kOldFields = 21, kFields = 22;

bool parse_flag(std::string_view s, bool& out) {
  if (s != "0" && s != "1") return false;
  out = s == "1";
  return true;
}

template <class T>
bool parse_optional(std::string_view s, std::optional<T>& out) {
  if (s.empty()) return true;
  T v{};
  if (!parse(s, v)) return false;
  out = v;
  return true;
}

std::string flag(bool b) { return b ? "1" : "0"; }

Result<TaskRow> row_from(const std::vector<std::string_view>& f) {
  TaskRow r;
  const auto knowledge = knowledge_from_string(std::string(f[4]));
  std::optional<int> free;
  bool ok = parse(f[0], r.pile) && parse(f[1], r.seed) && parse(f[2], r.objects) && !f[3].empty() &&
            knowledge && parse_optional(f[5], r.target) && parse(f[6], r.step) &&
            parse_optional(f[7], r.removed) && parse_flag(f[8], r.safe) &&
            parse_optional(f[9], free) && parse(f[10], r.seconds) && parse(f[11], r.states) &&
            parse(f[12], r.views) && parse(f[13], r.max_dU) && parse(f[14], r.sum_dU) &&
            parse(f[15], r.sum_dS) && parse(f[16], r.boxes_left) && parse_flag(f[17], r.rest) &&
            parse_flag(f[18], r.cleared) && parse_flag(f[19], r.target_removed);
  if (!ok || (free && *free != 0 && *free != 1)) return Error{"malformed fields"};
  if (free) r.collapse_free = *free == 1;
  r.planner = std::string(f[3]);
  r.knowledge = *knowledge;
  r.stop_reason = std::string(f[20]);
  if (f.size() > kOldFields && !parse_optional(f[21], r.held)) return Error{"malformed fields"};
  return r;
}

std::string without_commas(std::string s) {
  for (char& c : s)
    if (c == ',' || c == '\n') c = ';';
  return s;
}

}  // namespace

std::string task_rows_to_csv(const std::vector<TaskRow>& rows, bool header) {
  std::string out = header ? std::string(kHeader) + "\n" : "";
  for (const TaskRow& r : rows) {
    out += text_of(r.pile) + "," + text_of(r.seed) + "," + text_of(r.objects) + "," + r.planner +
           "," + to_string(r.knowledge) + "," + (r.target ? text_of(*r.target) : "") + "," +
           text_of(r.step) + "," + (r.removed ? text_of(*r.removed) : "") + "," + flag(r.safe) +
           "," + (r.collapse_free ? flag(*r.collapse_free) : "") + "," + text_of(r.seconds) + "," +
           text_of(r.states) + "," + text_of(r.views) + "," + text_of(r.max_dU) + "," +
           text_of(r.sum_dU) + "," + text_of(r.sum_dS) + "," + text_of(r.boxes_left) + "," +
           flag(r.rest) + "," + flag(r.cleared) + "," + flag(r.target_removed) + "," +
           without_commas(r.stop_reason) + "," + (r.held ? text_of(*r.held) : "") + "\n";
  }
  return out;
}

Result<std::vector<TaskRow>> task_rows_from_csv(std::string_view csv) {
  return csv::read_lines<TaskRow>(csv, "steps", {kOldFields, kFields}, row_from);
}

}  // namespace adom
