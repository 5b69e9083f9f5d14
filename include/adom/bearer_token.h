// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a bearer token may be: the visible ASCII characters of an HTTP header value, no space or
// control byte (a newline would end the header). The server's token file and every client's
// token are checked by this rule, and the sentence never contains the token: it is a secret.

#include <algorithm>
#include <string>
#include <string_view>

namespace adom {

/// Empty for a token that can be sent, else why not (without the token's text).
inline std::string bearer_token_problem(std::string_view token) {
  if (token.empty()) return "the token is empty";
  const auto bad =
      std::find_if(token.begin(), token.end(), [](char c) { return c < 0x21 || c > 0x7e; });
  if (bad == token.end()) return {};
  return "the token has a character that cannot be sent in a header (byte " +
         std::to_string(bad - token.begin() + 1) + " of " + std::to_string(token.size()) +
         " is a space, a control byte or not ASCII); the token is not shown";
}

}  // namespace adom
