#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Kubernetes Job manifest against the Kubernetes API schema (scripts/k8s-validate): valid as
# committed, and a copy with a wrong type and a missing field is refused (the check can fail).
#   test/k8s_manifest_test.sh SOURCE_DIR
set -euo pipefail
src=$1
validate=("node" "$src/scripts/k8s-validate/validate.mjs")
"${validate[@]}" "$src/docker/k8s-experiment-job.yaml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's/completions: 8/completions: "eight"/; s/      containers:/      containerz:/' \
  "$src/docker/k8s-experiment-job.yaml" >"$work/broken.yaml"
if "${validate[@]}" "$work/broken.yaml" 2>"$work/err.txt"; then
  echo "FAIL: a broken manifest passed"
  exit 1
fi
grep -q "completions must be integer" "$work/err.txt" && grep -q "required property containers" "$work/err.txt" ||
  { echo "FAIL: the broken manifest's errors were not named:"; cat "$work/err.txt"; exit 1; }
echo "k8s manifest: valid against the Kubernetes schema; a broken copy refused"
