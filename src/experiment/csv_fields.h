// SPDX-License-Identifier: Apache-2.0
#pragma once
// The fields of results.csv and steps.csv: numbers in their shortest round-trip form, read back
// exactly.

#include <charconv>
#include <string>
#include <string_view>
#include <vector>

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

}  // namespace adom::csv
