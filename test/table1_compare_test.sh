#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# scripts/table1-compare on two hand-made Table I runs of the same piles, its figures worked out
# by hand (the standard error of a mean over boxes takes the piles as the sampled units).
#   table1_compare_test.sh SOURCE_DIR
set -euo pipefail
script="$1/scripts/table1-compare"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/a/rows" "$work/b"
header=pile,seed,objects,selector,knowledge,selected,refused,seconds,rest,object,dU,dS,views
# Run A as an experiment directory (one file per pile, no header), run B as one results.csv.
cat >"$work/a/rows/pile-00001.csv" <<CSV
1,11,3,cha,full,3,0,1e-6,1,1,0.5,0,1
1,11,3,cha,full,3,0,1e-6,1,2,1.5,0,1
1,11,3,kba,full,3,0,1e-6,1,1,0,0,1
1,11,3,kba,full,3,0,1e-6,1,2,0,0,1
CSV
cat >"$work/a/rows/pile-00002.csv" <<CSV
2,22,3,cha,full,1,0,1e-6,0,2,0,0,1
2,22,3,cha,full,1,0,1e-6,0,3,0,0,1
2,22,3,kba,full,1,0,1e-6,1,2,0,0,1
2,22,3,kba,full,1,0,1e-6,1,3,0,0,1
CSV
cat >"$work/b/results.csv" <<CSV
$header
1,11,3,cha,full,3,0,1e-6,1,1,0.25,0,1
1,11,3,cha,full,3,0,1e-6,1,2,0.25,0,1
1,11,3,kba,full,3,0,1e-6,1,1,2,0,1
1,11,3,kba,full,3,0,1e-6,1,2,2,0,1
2,22,3,cha,full,1,0,1e-6,1,2,0.5,0,1
2,22,3,cha,full,1,0,1e-6,1,3,0.5,0,1
2,22,3,kba,full,1,0,1e-6,1,2,2,0,1
2,22,3,kba,full,1,0,1e-6,1,3,4,0,1
3,33,2,cha,full,1,0,1e-6,1,2,9,0,1
3,33,2,kba,full,1,0,1e-6,1,2,9,0,1
CSV
out=$("$script" "$work/a" "$work/b/results.csv" --names A,B)
echo "$out"
fail() { echo "table1-compare: FAILED: $1"; exit 1; }
# Pile 3 is B's only. CHA: A (2 + 0) / 4 boxes = 0.5 J, pile sums 2 and 0 about 1 each: standard
# error sqrt(2/1 * (1 + 1)) / 4 = 0.5; B 1.5 / 4 = 0.375, residuals -0.25 and 0.25: 0.125.
# A moved a box > 1 J in 1 of 2 piles (50% +- sqrt(0.25 / 2) = 35.4%), B in none; A's pile 2 was
# not at rest. KBA: B (4 + 6) / 4 = 2.5 J +- sqrt(2 * 2) / 4 = 0.5 against A's 0: a difference
# of 2.5, over twice its standard error.
grep -qF '2 piles in both (1..2)' <<<"$out" || fail "the common piles"
grep -qF '| cha full | 0.5 ± 0.5 | 0.375 ± 0.125 | -0.125 | 1 (50.0% ± 35.4%) | 0 (0.0% ± 0.0%) | -50.0 points | 1 | 0 |' <<<"$out" || fail "the CHA row"
grep -qF '| kba full | 0 ± 0 | 2.5 ± 0.5 | +2.5 * | 0 (0.0% ± 0.0%) | 2 (100.0% ± 0.0%) | +100.0 points | 0 | 0 |' <<<"$out" || fail "the KBA row"
# The same pile number drawn from another seed is not the same pile: refused, with the pile named.
sed -i 's/^1,11,/1,99,/' "$work/b/results.csv"
if msg=$("$script" "$work/a" "$work/b/results.csv" 2>&1); then fail "a seed mismatch accepted"; fi
grep -qF 'pile 1 has seed 11' <<<"$msg" || fail "the seed mismatch's sentence: $msg"
echo "table1-compare: the hand-worked figures hold"
