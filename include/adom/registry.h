// SPDX-License-Identifier: Apache-2.0
#pragma once
// A list of named implementations (selectors, physics engines): the one place `adom selectors`,
// the server's listings and the plug-in loaders read. Registration is explicit: each built-in
// has a register_*() function called from one list.

#include <algorithm>
#include <string>
#include <vector>

#include "adom/result.h"

namespace adom {

/// `Info` is a plain struct with a `name` (lower case, unique).
template <class Info>
class Registry {
 public:
  /// Fails when the name is empty or taken.
  Result<bool> add(Info info) {
    if (info.name.empty()) return Error{"a registered implementation needs a name"};
    if (find(info.name)) return Error{"'" + info.name + "' is already registered"};
    infos_.push_back(std::move(info));
    return true;
  }
  const Info* find(const std::string& name) const {
    auto it =
        std::find_if(infos_.begin(), infos_.end(), [&](const Info& i) { return i.name == name; });
    return it == infos_.end() ? nullptr : &*it;
  }
  const std::vector<Info>& list() const { return infos_; }
  /// "a, b, c": for error messages.
  std::string names() const {
    std::string out;
    for (const Info& i : infos_) out += (out.empty() ? "" : ", ") + i.name;
    return out;
  }

 private:
  std::vector<Info> infos_;
};

}  // namespace adom
