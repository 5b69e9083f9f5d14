// SPDX-License-Identifier: Apache-2.0
#pragma once
// Untrusted text (ids, names and keys from files and requests) as it may appear in an error
// message or a log line: quoted, escaped, and cut short, so it can neither forge a line nor make
// a message megabytes long.

#include <cstdio>
#include <string>
#include <string_view>

namespace adom {

/// 'text' with quotes, backslashes and non-printable bytes escaped (\xHH), and at most
/// `max_bytes` of it shown, followed by "...(N bytes)" when longer.
inline std::string quoted(std::string_view text, size_t max_bytes = 64) {
  std::string out = "'";
  for (size_t i = 0; i < text.size() && i < max_bytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\'' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  out += "'";
  if (text.size() > max_bytes) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace adom
