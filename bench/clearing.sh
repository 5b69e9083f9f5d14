#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The clearing loop's recovery policy measured (docs/hardware.md, "Clearing"): simulated
# hardware piles (the rig's camera, Kinect-like depth noise, KBA on what it perceives) cleared
# with --attempts 1 (stop at the first refused lift: the loop before the policy) and with the
# default 4. Prints, per policy: piles cleared, boxes removed, boxes left, refused lifts, summed dU.
#   bench/clearing.sh BUILD_DIR [PILES=20] [FIRST_SEED=1]
set -euo pipefail
build=$1 piles=${2:-20} first=${3:-1}
work=$(mktemp -d)
"$build/server/adom-server" --listen 127.0.0.1:0 --log-level warn --engine mujoco >"$work/server.txt" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 200); do grep -q '^listening on' "$work/server.txt" && break; sleep 0.05; done
port=$(sed -n 's/^listening on .*:\([0-9][0-9]*\)$/\1/p' "$work/server.txt")
client=("$build/client/adom-client" --server "127.0.0.1:$port")
printf '%-12s %8s %8s %6s %8s %10s\n' policy cleared removed left refused "sum dU (J)"
for attempts in 1 4; do
  cleared=0 removed=0 left=0 refused=0 du=0
  for seed in $(seq "$first" $((first + piles - 1))); do
    set +e
    "${client[@]}" clear --backend hardware --seed "$seed" --viewpoint 3,1,1.5 \
      --depth-noise 1.425e-3 --attempts "$attempts" >"$work/out.txt" 2>&1
    code=$?
    set -e
    [[ $code == 0 ]] && cleared=$((cleared + 1))
    [[ $code == 0 || $code == 3 ]] || { cat "$work/out.txt"; exit 1; }
    removed=$((removed + $(grep -c '^step .*: removed box' "$work/out.txt" || true)))
    last=$(grep -o '[0-9]* left' "$work/out.txt" | tail -1 | cut -d' ' -f1 || true)
    grep -q '^cleared in' "$work/out.txt" || left=$((left + ${last:-0}))
    refused=$((refused + $(grep -o 'refused: ' "$work/out.txt" | wc -l || true)))
    du=$(awk -v d="$du" '/^step .*removed box/ { for (i = 1; i <= NF; ++i) if ($i == "sum" && $(i+1) == "dU") s += $(i+2) } END { printf "%.6g", d + s }' "$work/out.txt")
    echo "seed $seed attempts $attempts: exit $code, $(tail -1 "$work/out.txt")" >&2
  done
  printf '%-12s %8s %8s %6s %8s %10s\n' "attempts=$attempts" "$cleared/$piles" "$removed" "$left" "$refused" "$du"
done
