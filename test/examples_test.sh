#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs the scripted-client examples end to end against a fresh adom-server:
#   examples_test.sh ADOM_SERVER ADOM_CLIENT CPP_EXAMPLE PYTHON_STUBS_DIR EXAMPLES_DIR PLUGIN_DIR
# Both examples clear the same seeded pile; they must remove every box, report the same steps
# (the server is deterministic, so two clients of one pile agree line for line) and leave no
# session behind.
set -euo pipefail
server=$1 client=$2 cpp_example=$3 stubs=$4 examples=$5 plugins=$6
work=$(mktemp -d)
"$server" --listen 127.0.0.1:0 --log-level warn --engine mujoco --plugin-dir "$plugins" >"$work/server.txt" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 200); do
  grep -q '^listening on' "$work/server.txt" && break
  sleep 0.05
done
port=$(sed -n 's/^listening on .*:\([0-9][0-9]*\)$/\1/p' "$work/server.txt")
[[ -n $port ]] || { echo "adom-server did not start"; exit 1; }
args=(--server "127.0.0.1:$port" --seed 1 --objects 10)

"$cpp_example" "${args[@]}" --selector kba | tee "$work/cpp.txt"
PYTHONPATH=$stubs /usr/bin/python3 "$examples/python/clear_pile.py" "${args[@]}" --selector kba |
  tee "$work/py.txt"

for f in cpp py; do
  grep -q '^cleared in 10 removals' "$work/$f.txt" || { echo "$f: the pile was not cleared"; exit 1; }
  # One box fewer after every step: 5 left, then 4, ..., 0.
  left=$(sed -n 's/.*, \([0-9]*\) left$/\1/p' "$work/$f.txt" | tr '\n' ' ')
  [[ $left == "9 8 7 6 5 4 3 2 1 0 " ]] || { echo "$f: boxes left after each step: $left"; exit 1; }
done
diff <(tail -n +2 "$work/cpp.txt") <(tail -n +2 "$work/py.txt") ||
  { echo "the C++ and Python clients disagree on the same pile"; exit 1; }

sessions=$("$client" --server "127.0.0.1:$port" sessions)
if grep -q sessionId <<<"$sessions"; then echo "a session was left open: $sessions"; exit 1; fi

# A failed call is a sentence with the status, exit 1, and no session left behind.
if PYTHONPATH=$stubs /usr/bin/python3 "$examples/python/clear_pile.py" "${args[@]}" \
    --selector nope 2>"$work/err.txt"; then
  echo "an unknown selector was accepted"; exit 1
fi
grep -q 'SelectObject failed: NOT_FOUND' "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
if "$cpp_example" "${args[@]}" --selector nope 2>"$work/err.txt"; then
  echo "an unknown selector was accepted"; exit 1
fi
grep -q 'SelectObject failed: NOT_FOUND' "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
# adom-client clear refuses a misspelt selector before generating a pile for it.
if "$client" --server "127.0.0.1:$port" clear --seed 1 --objects 10 --selector nope 2>"$work/err.txt"; then
  echo "adom-client clear accepted an unknown selector"; exit 1
fi
grep -q "no selector named 'nope' (known: cha, dba, kba, okba, kbar, sea, osea, top; plug-ins" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
sessions=$("$client" --server "127.0.0.1:$port" sessions)
if grep -q sessionId <<<"$sessions"; then echo "a failed run left a session: $sessions"; exit 1; fi
# A negative seed is bad input (exit 2), in both examples.
for example in "$cpp_example" "/usr/bin/python3 $examples/python/clear_pile.py"; do
  set +e
  PYTHONPATH=$stubs $example --server "127.0.0.1:$port" --seed -1 2>"$work/err.txt"
  code=$?
  set -e
  [[ $code == 2 ]] && grep -q 'must be >= 0' "$work/err.txt" || { echo "$example: --seed -1 gave $code"; cat "$work/err.txt"; exit 1; }
done

# adom-client watch prints one line per event, as README says.
id=$("$client" --server "127.0.0.1:$port" create --seed 3 --objects 5 --engine mujoco)
"$client" --server "127.0.0.1:$port" watch --session "$id" >"$work/watch.txt" &
watcher=$!
# A second watcher records the next removal that happens (the failed one records nothing).
"$client" --server "127.0.0.1:$port" watch --session "$id" --record-poses "$work/removal.json" >"$work/recorder.txt" &
recorder=$!
for _ in $(seq 200); do
  grep -q '^WATCHING' "$work/watch.txt" && grep -q '^WATCHING' "$work/recorder.txt" && break
  sleep 0.05
done
# adom-client view writes the live session's pile as the 3-D page, KBA's ranks on its 5 boxes
# (the page itself is tested in a browser: view_page_test.mjs).
"$client" --server "127.0.0.1:$port" view --session "$id" --selector kba --out "$work/session.html"
[[ $(grep -o '"id":[0-9]*,"p"' "$work/session.html" | wc -l) == 5 ]] &&
  grep -q '"ranks":{"1":' "$work/session.html" && grep -q '"selected":[0-9]' "$work/session.html" ||
  { echo "adom-client view: not the session's 5 boxes with KBA's ranks"; exit 1; }

# A box the pile lacks: NOT_FOUND is bad input, exit 2 (as adom's), and watchers hear FAILED.
set +e
"$client" --server "127.0.0.1:$port" remove --session "$id" --object 99 2>"$work/err.txt"
code=$?
set -e
[[ $code == 2 ]] && grep -q 'RemoveObject failed: .*no box 99 (NOT_FOUND)' "$work/err.txt" ||
  { echo "remove --object 99 gave $code"; cat "$work/err.txt"; exit 1; }
"$client" --server "127.0.0.1:$port" remove --session "$id" --object 1 >/dev/null
wait "$recorder"
"$client" --server "127.0.0.1:$port" view --session "$id" --poses "$work/removal.json" --out "$work/replay.html"
grep -q '"removed":1,"frames":\[{"t":' "$work/replay.html" &&
  [[ $(grep -o '"id":[0-9]*,"p".\{0,120\}"size"' "$work/replay.html" | wc -l) == 5 ]] ||
  { echo "adom-client view --poses: not the recorded removal of box 1 from 5 boxes"; exit 1; }
"$client" --server "127.0.0.1:$port" close --session "$id"
wait "$watcher"
kinds=$(cut -d' ' -f1 "$work/watch.txt" | uniq | tr '\n' ' ')
[[ $kinds == "WATCHING REMOVING FAILED REMOVING POSES SETTLED CLOSED " ]] || { cat "$work/watch.txt"; exit 1; }
grep -q '^FAILED sim_time=[0-9.]* object=99 boxes=0 error=".*no box 99"$' "$work/watch.txt" ||
  { cat "$work/watch.txt"; exit 1; }
grep -q '^REMOVING sim_time=[0-9.]* object=1 boxes=5$' "$work/watch.txt" || { cat "$work/watch.txt"; exit 1; }
# One clock per session: sim_time never runs back, from the generation's end to the removal's.
sort -c -s -g -t= -k2,2 <(sed 's/^[A-Z]* //' "$work/watch.txt") ||
  { echo "sim_time ran back"; cat "$work/watch.txt"; exit 1; }
grep -Eq '^SETTLED sim_time=[0-9.]+ object=1 boxes=4 max_du=[-0-9.e]+ sum_du=[-0-9.e]+ rest=(true|false)$' \
  "$work/watch.txt" || { cat "$work/watch.txt"; exit 1; }
# Drivers from the client: the one_box camera plug-in (a 0.4 x 0.3 x 0.2 m box, marker colour 0
# on +x) with the replay arm; `info` lists it; an unknown driver is refused, exit 2.
cat >"$work/one_box.json" <<'TABLE'
{"markers": [{"id": 1, "colour": "#ff0000", "size": {"x": 0.4, "y": 0.3, "z": 0.2}, "face": "+x", "density": 2300}]}
TABLE
grep -q '"one_box"' <<<"$("$client" --server "127.0.0.1:$port" info)" || { echo "info does not list one_box"; exit 1; }
id=$("$client" --server "127.0.0.1:$port" create --backend hardware --driver one_box --table "$work/one_box.json")
[[ $(grep -c '"visibleVertices"' <<<"$("$client" --server "127.0.0.1:$port" observe --session "$id")") == 1 ]] ||
  { echo "the one_box camera's session does not see one box"; exit 1; }
"$client" --server "127.0.0.1:$port" close --session "$id"
set +e
"$client" --server "127.0.0.1:$port" create --backend hardware --driver webcam --table "$work/one_box.json" 2>"$work/err.txt"
code=$?
"$client" --server "127.0.0.1:$port" create --backend hardware --driver one_box --driver-param device \
  --table "$work/one_box.json" 2>"$work/err2.txt"
code2=$?
set -e
[[ $code == 2 ]] && grep -q "no camera driver 'webcam' (this server has: kinect, one_box)" "$work/err.txt" ||
  { echo "an unknown driver gave $code"; cat "$work/err.txt"; exit 1; }
[[ $code2 == 2 ]] && grep -q "takes key=value" "$work/err2.txt" || { echo "--driver-param device gave $code2"; cat "$work/err2.txt"; exit 1; }

# adom-client's exit code per status: INVALID_ARGUMENT from the server is bad input, 2 (the
# issue's own example); a server that is not there is UNAVAILABLE, 1.
set +e
"$client" --server "127.0.0.1:$port" create --backend hardware --seed 3 --objects 5 --depth-noise -1 2>"$work/err.txt"
invalid=$?
"$client" --server "127.0.0.1:1" --timeout 2 sessions 2>"$work/err2.txt"
unavailable=$?
set -e
[[ $invalid == 2 ]] && grep -q '(INVALID_ARGUMENT)$' "$work/err.txt" ||
  { echo "--depth-noise -1 gave $invalid"; cat "$work/err.txt"; exit 1; }
[[ $unavailable == 1 ]] && grep -q '(UNAVAILABLE)$\|(DEADLINE_EXCEEDED)$' "$work/err2.txt" ||
  { echo "a missing server gave $unavailable"; cat "$work/err2.txt"; exit 1; }

# The clearing loop recovers from a refused lift (docs/hardware.md, "Clearing"): on seed 4's
# pile the arm cannot lift one of KBA's picks (the eighth, since perception fits planes to inverse
# depth; the third before); stopping there is "not cleared", exit 3; trying the
# pick straight up (then the next-ranked boxes) clears it. Both say what was refused.
rig=(clear --backend hardware --seed 4 --viewpoint 3,1,1.5 --depth-noise 1.425e-3)
set +e
"$client" --server "127.0.0.1:$port" "${rig[@]}" --attempts 1 >"$work/once.txt" 2>&1
once=$?
"$client" --server "127.0.0.1:$port" "${rig[@]}" >"$work/recovers.txt" 2>&1
recovers=$?
set -e
[[ $once == 3 ]] && grep -q '^step [0-9]*: the arm could lift none of the candidates; box .* refused: .*; not cleared$' "$work/once.txt" ||
  { echo "--attempts 1 gave $once"; cat "$work/once.txt"; exit 1; }
[[ $recovers == 0 ]] && grep -q '^cleared in [0-9]* removals, .*, [1-9][0-9]* refused lifts$' "$work/recovers.txt" &&
  grep -q 'removed box .* (choice [1-9], straight up;.*refused: ' "$work/recovers.txt" ||
  { echo "the default policy gave $recovers"; cat "$work/recovers.txt"; exit 1; }

# A simulated rig with a second camera: every look fuses both (ObserveResponse.moreViewpoints);
# a camera given without its z is refused with exit status 2 before anything is created.
id=$("$client" --server "127.0.0.1:$port" create --backend hardware --seed 3 --objects 8 \
  --engine mujoco --more-camera -3,0.5,2)
"$client" --server "127.0.0.1:$port" observe --session "$id" >"$work/observe.json"
grep -q '"moreViewpoints"' "$work/observe.json" || { echo "no second camera"; exit 1; }
"$client" --server "127.0.0.1:$port" close --session "$id"
set +e
"$client" --server "127.0.0.1:$port" create --backend hardware --seed 3 --objects 5 \
  --more-camera 1,2 2>"$work/err.txt"
code=$?
set -e
[[ $code == 2 ]] && grep -q 'takes x,y,z' "$work/err.txt" || { echo "--more-camera 1,2 gave $code"; cat "$work/err.txt"; exit 1; }
echo "examples: both clients cleared the pile"
