#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# scripts/tasks-vs-oracle on two hand-made runs of the same two piles, its figures worked out by
# hand: pile 1 the oracle clears without a collapse (order found at step 1), pile 2 it cannot
# (none exists); the planner collapses both (2.5 J, then 4 J), once where the oracle did not.
#   tasks_vs_oracle_test.sh SOURCE_DIR
set -euo pipefail
script="$1/scripts/tasks-vs-oracle"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
header=pile,seed,objects,planner,knowledge,target,step,removed,safe,collapse_free,seconds,states,views,max_dU,sum_dU,sum_dS,boxes_left,rest,cleared,target_removed,stop_reason
cat >"$work/oracle.csv" <<CSV
$header
1,11,2,oracle,full,,1,5,1,1,2,3,1,0.5,0.5,0,1,1,0,0,
1,11,2,oracle,full,,2,6,1,1,4,1,1,0.25,0.25,0,0,1,0,0,
1,11,2,oracle,full,,3,,1,,0,0,1,0,0,0,0,1,1,0,
2,22,1,oracle,full,,1,7,0,0,6,9,1,3,3,0,0,1,0,0,
2,22,1,oracle,full,,2,,1,,0,0,1,0,0,0,0,1,1,0,
CSV
cat >"$work/planner.csv" <<CSV
$header
1,11,2,greedy:kba,full,,1,6,1,,0.5,0,1,2.5,2.75,0.1,1,1,0,0,
1,11,2,greedy:kba,full,,2,5,1,,0.5,0,1,0,0,0,0,1,0,0,
1,11,2,greedy:kba,full,,3,,1,,0,0,1,0,0,0,0,1,1,0,
2,22,1,greedy:kba,full,,1,7,1,,1,0,1,4,4.5,0.2,0,1,0,0,
2,22,1,greedy:kba,full,,2,,1,,0,0,1,0,0,0,0,1,1,0,
3,33,1,greedy:kba,full,,1,9,1,,1,0,1,0,0,0,0,1,0,0,
CSV
out=$("$script" "$work/oracle.csv" "$work/planner.csv")
echo "$out"
fail() { echo "tasks-vs-oracle: FAILED: $1"; exit 1; }
# Pile 3 is the planner's only: 2 piles compared. Oracle: summed dU (0.75 + 3) / 2 = 1.875 J,
# 1 pile with a collapse, 1.5 removals, 4 s a step; the planner: (2.75 + 4.5) / 2 = 3.625 J,
# ratio 1.93, summed dS (0.1 + 0.2) / 2 = 0.15 m.
grep -q '^2 piles (1..2)\. .*exists in 1, none exists in 1, undecided in 0\.$' <<<"$out" || fail "the verdicts"
grep -qF '| oracle (reads the truth) | - | 1 | 0 | 0 | 1.88 | 1 | 0 | 1.5 | 4 |' <<<"$out" || fail "the oracle's row"
grep -qF '| greedy:kba | full | 2 | +1 | 1 | 3.62 | 1.93 | 0.15 | 1.5 | 0.667 |' <<<"$out" || fail "the planner's row"
# A second run's planner, and the piles where the oracle beats greedy:kba by > 1 J summed (pile 1:
# 0.75 against 2.75 J; pile 2: 3 against 4.5 J), where lookahead is gentler too only in pile 2.
cat >"$work/lookahead.csv" <<CSV
$header
1,11,2,lookahead,full,,1,5,1,,0.5,0,1,2,2.5,0,1,1,0,0,
1,11,2,lookahead,full,,2,6,1,,0.5,0,1,0,0,0,0,1,1,0,
2,22,1,lookahead,full,,1,7,1,,1,0,1,0.5,0.5,0,0,1,0,0,
CSV
two=$("$script" "$work/oracle.csv" "$work/planner.csv" "$work/lookahead.csv" --against greedy:kba)
echo "$two"
grep -qF '| lookahead | full | 1 | +0 | 1 | 1.5 | 0.80 | 0 | 1.5 | 0.667 |' <<<"$two" || fail "the second run's row"
grep -qF 'full: the oracle is gentler than greedy:kba (by > 1 J summed) in 2 piles: 1, 2.' <<<"$two" || fail "the piles the oracle is gentler in"
grep -qF -- '- lookahead: gentler than greedy:kba there too in 1 of 2' <<<"$two" || fail "lookahead's count"
# Piles that are not the same (another seed) are refused.
sed -i 's/^2,22,/2,23,/' "$work/planner.csv"
if "$script" "$work/oracle.csv" "$work/planner.csv" 2>"$work/err"; then fail "accepted other piles"; fi
grep -q 'pile 2 has seed 22 .* and 23 .*not the same piles' "$work/err" || fail "$(cat "$work/err")"
echo "tasks-vs-oracle: the hand-worked figures"
