// SPDX-License-Identifier: Apache-2.0
#pragma once
// Untrusted text (ids, names and keys from files and requests) as it may appear in an error
// message or a log line: quoted, escaped, and cut short, so it can neither forge a line nor make
// a message megabytes long. The one containment rule of the project: every untrusted string goes
// through quoted(), and every status the server sends through contained().

#include <algorithm>
#include <cstdio>
#include <string>
#include <string_view>

namespace adom {

/// `text` with backslashes, non-printable and non-ASCII bytes escaped (\xHH), and `also` (a
/// quote, or nothing) escaped by a backslash; at most `max_bytes` of it shown, followed by
/// "...(N bytes)" when longer.
inline std::string escaped(std::string_view text, size_t max_bytes, char also = '\0') {
  std::string out;
  for (size_t i = 0; i < text.size() && i < max_bytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\\' || (also && c == static_cast<unsigned char>(also))) {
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
  if (text.size() > max_bytes) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

/// 'text', quoted and escaped, at most `max_bytes` of it: for a name inside a sentence.
inline std::string quoted(std::string_view text, size_t max_bytes = 64) {
  std::string out =
      "'" + escaped(text.substr(0, std::min(text.size(), max_bytes)), max_bytes, '\'') + "'";
  if (text.size() > max_bytes) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

/// A whole message that may hold untrusted text (a status, a log line's error): one line of
/// printable ASCII, at most kMaxMessageBytes. The last net under quoted(), at the server's edge.
inline constexpr size_t kMaxMessageBytes = 1024;
inline std::string contained(std::string_view message) {
  return escaped(message, kMaxMessageBytes);
}

}  // namespace adom
