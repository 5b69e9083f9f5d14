// SPDX-License-Identifier: Apache-2.0
#pragma once
// The experiment directory's layout and manifest (docs/experiment.md), shared by running an
// experiment (experiment.cc) and merging shards (merge.cc).

#include <string>
#include <string_view>
#include <vector>

#include "adom/experiment.h"
#include "adom/v1/experiment.pb.h"

namespace adom::experiment_dir {

std::string pile_path(const std::string& dir, int k);  // DIR/piles/pile-NNNNN.json
std::string rows_path(const std::string& dir, int k);  // DIR/rows/pile-NNNNN.csv
/// Written under a temporary name and renamed, so an interrupted run never leaves half a file
/// that a resume would trust.
Result<bool> write_atomically(const std::string& path, std::string_view text);

v1::ExperimentManifest manifest_of(const ExperimentSpec& spec);
Result<v1::ExperimentManifest> read_manifest(const std::string& dir);
/// The spec a manifest describes, as far as the report needs it.
ExperimentSpec spec_of(const v1::ExperimentManifest& m);
/// The generation options of the piles an experiment holds (its own, or the origin it recorded).
v1::PileOrigin pile_origin_of(const v1::ExperimentManifest& source);
/// The first field (other than the shard) in which two manifests differ, as "seed: 5 -> 6"
/// (a's value -> b's), or "" for the same experiment.
std::string experiment_difference(const v1::ExperimentManifest& a, const v1::ExperimentManifest& b);

Result<std::vector<ResultRow>> read_rows(const std::string& path);

/// The run a figure comes from, for its title: "500 piles of 5-25 boxes, seed 2013, mujoco;
/// adom 0.2.0 (git 64d6dfe)".
std::string run_caption(const ExperimentSpec& spec);
/// Whether a pile's rows file reads as the spec's kind of rows (results or task steps).
Result<bool> check_rows(const std::string& path, const ExperimentSpec& spec);
/// From the rows files of `piles` in `dir`: results.csv, table1.md and the plots, or for a task
/// steps.csv, tasks.md and the cumulative-dU figure.
Result<bool> write_report(const std::string& dir, const std::vector<int>& piles,
                          const ExperimentSpec& spec);
/// Creates DIR/piles and DIR/rows and writes the manifest, or checks the one already there.
Result<bool> prepare(const std::string& dir, const v1::ExperimentManifest& manifest);

}  // namespace adom::experiment_dir
