// SPDX-License-Identifier: Apache-2.0
#pragma once
// `--engine NAME` and `--physics KEY=VALUE`, the same on every command that simulates.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "adom/generator.h"
#include "adom/physics.h"

namespace adom::cli {

struct PhysicsOptions {
  std::string engine = PhysicsParams{}.engine;
  std::vector<std::string> settings;  // "key=value"
};

/// For --seed: CLI11 would read "-1" into a uint64 as 2^64 - 1.
inline const CLI::Validator kSeedCheck(
    [](std::string& s) {
      return !s.empty() && s[0] == '-' ? std::string("a seed is a whole number >= 0") : "";
    },
    "SEED");

/// Adds both options to `cmd`; `options` must outlive the parse.
void add_physics_options(CLI::App* cmd, PhysicsOptions& options);

/// The parameters the options name; throws BadInput with a sentence on an unknown engine, an
/// unknown key or a value out of range.
PhysicsParams physics_from(const PhysicsOptions& options);

/// `--certify-engines A,B` on commands that generate piles: engines that must certify them too.
void add_certify_engines_option(CLI::App* cmd, std::vector<std::string>& engines);

/// The generator's policy with those engines; throws BadInput on an unknown one.
CertifyPolicy certify_policy_from(const std::vector<std::string>& engines);

}  // namespace adom::cli
