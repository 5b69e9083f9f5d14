#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# scripts/retrieval-from-clearing on hand-made rows: greedy:kba clears pile 1 (boxes 5, 6, 7) and
# pile 2 (box 8); the targets are box 6 and box 8, so the retrievals are the first two steps of
# pile 1 and the one step of pile 2, each with its end row. Lookahead plans towards the goal and
# is left out; a target the clearing never removed, or another pile's seed, is refused.
#   retrieval_from_clearing_test.sh SOURCE_DIR
set -euo pipefail
script="$1/scripts/retrieval-from-clearing"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
header=pile,seed,objects,planner,knowledge,target,step,removed,safe,collapse_free,seconds,states,views,max_dU,sum_dU,sum_dS,boxes_left,rest,cleared,target_removed,stop_reason
cat >"$work/clear.csv" <<CSV
$header
1,11,3,greedy:kba,full,,1,5,1,,0.5,0,1,0.25,0.5,0.1,2,1,0,0,
1,11,3,greedy:kba,full,,2,6,1,,0.5,0,1,2,3,0.2,1,1,0,0,
1,11,3,greedy:kba,full,,3,7,1,,0.5,0,1,0,0,0,0,1,0,0,
1,11,3,greedy:kba,full,,4,,1,,0,0,1,0,0,0,0,1,1,0,
1,11,3,lookahead,full,,1,6,1,,0.5,0,1,0,0,0,2,1,0,0,
2,22,1,greedy:kba,full,,1,8,1,,0.5,0,1,0,0,0,0,1,0,0,
2,22,1,greedy:kba,full,,2,,1,,0,0,1,0,0,0,0,1,1,0,
CSV
cat >"$work/retrieve.csv" <<CSV
$header
1,11,3,retrieve,full,6,1,5,1,,0.5,0,1,0.25,0.5,0.1,2,1,0,0,
1,11,3,retrieve,full,6,2,,1,,0,0,1,0,0,0,2,1,0,1,
2,22,1,retrieve,full,8,1,8,1,,0.5,0,1,0,0,0,0,1,0,0,
CSV
fail() { echo "retrieval-from-clearing: FAILED: $1"; exit 1; }
expected="$header
1,11,3,greedy:kba,full,6,1,5,1,,0.5,0,1,0.25,0.5,0.1,2,1,0,0,
1,11,3,greedy:kba,full,6,2,6,1,,0.5,0,1,2,3,0.2,1,1,0,0,
1,11,3,greedy:kba,full,6,3,,1,,0,0,1,0,0,0,1,1,0,1,
2,22,1,greedy:kba,full,8,1,8,1,,0.5,0,1,0,0,0,0,1,0,0,
2,22,1,greedy:kba,full,8,2,,1,,0,0,1,0,0,0,0,1,0,1,"
out=$("$script" "$work/clear.csv" "$work/retrieve.csv")
[ "$out" = "$expected" ] || { diff <(echo "$expected") <(echo "$out") || true; fail "the rows"; }
sed 's/^2,22,1,retrieve,full,8,/2,22,1,retrieve,full,9,/' "$work/retrieve.csv" >"$work/other-target.csv"
if "$script" "$work/clear.csv" "$work/other-target.csv" >/dev/null 2>"$work/err"; then fail "accepted a target never removed"; fi
grep -q "never removed pile 2's target, box 9" "$work/err" || fail "$(cat "$work/err")"
sed 's/^2,22,/2,23,/' "$work/retrieve.csv" >"$work/other-seed.csv"
if "$script" "$work/clear.csv" "$work/other-seed.csv" >/dev/null 2>"$work/err"; then fail "accepted other piles"; fi
grep -q 'pile 2 has seed 22 .* and 23 .*not the same piles' "$work/err" || fail "$(cat "$work/err")"
echo "retrieval-from-clearing: the hand-made retrievals"
