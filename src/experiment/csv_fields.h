// SPDX-License-Identifier: Apache-2.0
#pragma once
// The fields of results.csv and steps.csv: numbers in their shortest round-trip form, read back
// exactly.

#include <algorithm>
#include <charconv>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "adom/result.h"

namespace adom::csv {

template <class T>
std::string text_of(T value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

template <class T>
bool parse(std::string_view s, T& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  for (size_t comma; (comma = line.find(',', start)) != std::string_view::npos; start = comma + 1)
    fields.push_back(line.substr(start, comma - start));
  fields.push_back(line.substr(start));
  return fields;
}

/// Every line of `csv` (a first line starting "pile,seed," is its header) as a Row read by
/// `read(fields)`, which returns a Result<Row>; a line with a field count `widths` does not allow
/// is an error naming `what` and the line.
template <class Row, class Read>
Result<std::vector<Row>> read_lines(std::string_view csv, const char* what,
                                    const std::vector<size_t>& widths, Read read) {
  std::vector<Row> rows;
  std::istringstream in{std::string(csv)};
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("pile,seed,", 0) == 0) continue;
    const auto fields = split(line);
    const std::string where = std::string(what) + " line " + std::to_string(number) + ": ";
    if (std::find(widths.begin(), widths.end(), fields.size()) == widths.end())
      return Error{where + "expected " + std::to_string(widths.back()) + " fields"};
    Result<Row> row = read(fields);
    if (!row) return Error{where + row.error()};
    rows.push_back(std::move(row).value());
  }
  return rows;
}

}  // namespace adom::csv
