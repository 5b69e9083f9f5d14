#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The container's runtime packages (scripts/runtime-packages, what docker/Dockerfile installs)
# provide every library the installed binaries need. Checked independently of the script's ldd
# and dpkg -S: each binary's direct NEEDED entries (readelf) must be a file of a listed package
# (dpkg -L), and the Dockerfile must install the derived list, not a typed one.
#   test/runtime_packages_test.sh SOURCE_DIR BINARY...
set -euo pipefail
src=$1
shift
list=$(bash "$src/scripts/runtime-packages" "$@")
[[ -n $list ]] || { echo "FAIL: no packages listed"; exit 1; }
files=$(xargs dpkg -L <<<"$list" | awk -F/ '{ print $NF }' | sort -u)
for bin in "$@"; do
  for needed in $(readelf -d "$bin" | awk '/\(NEEDED\)/ { gsub(/[][]/, "", $5); print $5 }'); do
    grep -qxF "$needed" <<<"$files" ||
      { echo "FAIL: $bin needs $needed, which no runtime package provides"; exit 1; }
  done
done
grep -q 'scripts/runtime-packages' "$src/docker/Dockerfile" ||
  { echo "FAIL: docker/Dockerfile does not install the derived package list"; exit 1; }
if grep -A3 '^FROM \${RUNTIME_BASE}' "$src/docker/Dockerfile" | grep -q 'install.*lib[a-z]'; then
  echo "FAIL: docker/Dockerfile's runtime stage types library packages by hand"
  exit 1
fi
echo "runtime packages: $(wc -l <<<"$list") cover every library of $# binaries"
