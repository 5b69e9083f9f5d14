// SPDX-License-Identifier: Apache-2.0
#pragma once
// A command line CLI11 could not parse, told as one sentence of ours (issue 34): the misspelt
// command or flag with the nearest real one, a value that is not the number a flag takes, a
// required flag. Shared by `adom` and `adom-client`, so that the same mistake reads the same.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <string>
#include <vector>

namespace adom::cli {

/// Edit distance, for naming the command or flag a misspelt one was meant to be.
inline size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// " (did you mean 'X'?)" for the nearest of `names` within 3 edits of `word`, or "".
inline std::string did_you_mean(const std::string& word, const std::vector<std::string>& names) {
  std::string nearest;
  size_t best = 3;  // farther than this is no spelling of it
  for (const std::string& n : names)
    if (const size_t d = edit_distance(word, n); d < best) best = d, nearest = n;
  return nearest.empty() ? "" : " (did you mean '" + nearest + "'?)";
}

namespace detail {

// The deepest subcommand the parse reached, or the app.
inline const CLI::App* reached(const CLI::App& app) {
  const CLI::App* at = &app;
  for (;;) {
    const auto subs = at->get_subcommands();
    if (subs.empty()) return at;
    at = subs.front();
  }
}

// The long flags (--name) `cmd` and its parents take.
inline std::vector<std::string> flags_of(const CLI::App* cmd) {
  std::vector<std::string> flags;
  for (; cmd; cmd = cmd->get_parent())
    for (const CLI::Option* o : cmd->get_options())
      for (const std::string& l : o->get_lnames()) flags.push_back("--" + l);
  return flags;
}

inline std::string command_path(const CLI::App* cmd, const std::string& program) {
  std::string path;
  for (; cmd && cmd->get_parent(); cmd = cmd->get_parent()) path = " " + cmd->get_name() + path;
  return program + path;
}

}  // namespace detail

/// The sentence for a failed parse (prefixed with `program` and the command), or "" where
/// CLI11's own answer is the right one (--help, --version: app.exit prints them).
inline std::string parse_error_sentence(const CLI::App& app, const CLI::ParseError& e, int argc,
                                        char** argv, const std::string& program) {
  if (e.get_exit_code() == 0) return "";  // --help, --version
  const CLI::App* cmd = detail::reached(app);
  const std::string where = detail::command_path(cmd, program);
  if (cmd == &app) {
    // No command recognised: name the first word that is not an option (nor a global option's
    // value), with the nearest command.
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    for (int i = 1; i < argc; ++i) {
      const std::string word = argv[i];
      if (word.empty() || word[0] == '-') {
        const CLI::Option* global = app.get_option_no_throw(word);
        if (global && global->get_items_expected_min() > 0) ++i;
        continue;
      }
      return program + ": no command '" + word + "'" + did_you_mean(word, names) +
             "; the commands are " + list;
    }
    if (dynamic_cast<const CLI::RequiredError*>(&e))
      return program + ": say which command; the commands are " + list;
  }
  // A flag the command does not take, wherever it stands (CLI11 may report a required flag
  // first, when the misspelt one was meant to be it).
  const std::vector<std::string> flags = detail::flags_of(cmd);
  for (int i = 1; i < argc; ++i) {
    std::string word = argv[i];
    if (word.rfind("--", 0) != 0 || word == "--") continue;
    word = word.substr(0, word.find('='));
    if (std::find(flags.begin(), flags.end(), word) == flags.end())
      return where + ": no option '" + word + "'" + did_you_mean(word, flags) + " (" + where +
             " --help lists them)";
  }
  const std::string what = e.what();
  if (dynamic_cast<const CLI::ConversionError*>(&e)) {
    // "Could not convert: --objects = abc"
    const size_t colon = what.find(": "), equals = what.find(" = ");
    if (colon != std::string::npos && equals != std::string::npos && equals > colon) {
      const std::string flag = what.substr(colon + 2, equals - colon - 2);
      const std::string value = what.substr(equals + 3);
      const CLI::Option* o = cmd->get_option_no_throw(flag);
      const std::string type = o ? o->get_type_name() : "";
      const std::string wanted = type.find("INT") != std::string::npos ? "a whole number"
                                 : type == "FLOAT"                     ? "a number"
                                                                       : "a value of its kind";
      return where + ": " + flag + " takes " + wanted + ", not '" + value + "'";
    }
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) && what.find(" missing") != std::string::npos)
    return where + ": " + what.substr(0, what.find(':')) + " needs a value";  // "--scene: 1 ..."
  if (dynamic_cast<const CLI::ExtrasError*>(&e))
    return where + ": " + what + " (" + where + " --help lists what it takes)";
  return where + ": " + what;
}

}  // namespace adom::cli
