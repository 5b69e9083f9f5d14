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

/// How the commands that generate piles make them: `--drop-engine E` and `--certify-engines A,B`.
struct GenerationOptions {
  std::string drop_engine;  // "": the default for the pile's engine
  std::vector<std::string> certify_engines;
  double certify_creep = kDefaultCertifyCreep;  // m/s; 0: none
};
void add_generation_options(CLI::App* cmd, GenerationOptions& options);

/// The generator's policy of those options; throws BadInput on an unknown engine.
CertifyPolicy certify_policy_from(const GenerationOptions& options);

}  // namespace adom::cli
